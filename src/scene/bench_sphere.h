// The scene of `bench --scaling` (issue 6), built in code: its own file so that both pipetrace
// and the llvmpipe comparator (src/llvmpipe/) draw the very same one.
#pragma once
#include "scene/scene.h"

namespace pt {

// An icosphere of `frequency` (20 f^2 triangles), radius 1, its centre 3 units in front of the
// eye (D = 1, F = 10, h = 0.5), Gouraud-lit by ambient and one point light, on a size x size
// image; `cull` sets the object's backface culling (E9).
Scene bench_sphere_scene(int frequency, bool cull, int size);

}  // namespace pt
