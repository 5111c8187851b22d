// The accuracy knobs, set from outside the scene file (the command line, the accuracy bench):
// each applied to the scene and written down in Scene::overrides in place of its default.
#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace pt {

// knob: "shading" (none, flat, gouraud, phong: every object), "interpolation" (affine,
// perspective), "arithmetic" (exact, float, double), "samples" (1, 4, 16), "tessellation" (a
// whole number; every surface), "depth" (float32, unorm16, unorm24). InputError for a value the
// knob does not take.
void set_knob(Scene& scene, const std::string& knob, const std::string& value);

// The values each knob takes, in order of cost (tessellation: the levels the bench tries).
std::vector<std::string> knob_values(const std::string& knob);
const std::vector<std::string>& knob_names();

// The scene's current value of a knob, as set_knob would write it ("mixed" for shading when
// objects differ).
std::string knob_value(const Scene& scene, const std::string& knob);

}  // namespace pt
