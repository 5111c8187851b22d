#include "base/stage.h"

namespace pt {
namespace {
constexpr const char* kNames[kStageCount] = {"world",  "eye",    "cull",  "clip",
                                             "screen", "raster", "depth", "shade"};
}  // namespace

const char* stage_name(Stage s) { return kNames[int(s)]; }

std::optional<Stage> stage_from_name(const std::string& name) {
  for (int i = 0; i < kStageCount; ++i)
    if (name == kNames[i]) return Stage(i);
  return std::nullopt;
}

}  // namespace pt
