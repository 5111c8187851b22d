#include "base/boundaries.h"

namespace pt {

const char* const kPlaneNames[6] = {"left", "right", "bottom", "top", "near", "far"};
const char* const kBoundaryNames[6] = {"w+x", "w-x", "w+y", "w-y", "z", "w-z"};

}  // namespace pt
