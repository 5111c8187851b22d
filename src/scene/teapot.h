// The Utah teapot (Martin Newell, 1975) as 32 bicubic Bezier patches, built in.
#pragma once
#include <vector>

#include "scene/bezier.h"

namespace pt {

// The 32 patches in model space, y up: standing on y = 0, lid up +y, spout towards +x, in the
// data's own size (no scaling). Each patch is wound so that cross(dS/du, dS/dv) points out of
// the teapot (scene/surfaces.h's convention).
std::vector<Patch> teapot_patches();

}  // namespace pt
