// The accuracy bench's plot as an SVG file: error (RMSE, mean over channels) against time (ms),
// one point per setting, shaped and coloured by knob, the Pareto front as a step line.
#pragma once
#include <string>

#include "scene/scene.h"

namespace pt {

// `accuracy` is accuracy.json's content (accuracy/bench.h).
void write_accuracy_svg(const std::string& path, const ojson& accuracy);

}  // namespace pt
