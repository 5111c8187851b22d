// The scene's lights and an object's material as GL fixed-function lighting, per vertex.
#pragma once
#include "scene/scene.h"

namespace pt::llvmpipe {

// Sets GL_LIGHTING for `object` of `scene`: its ambient lights summed into the light model's
// ambient, each point or directional light a GL light (at most GL's 8), the material's E24
// terms. Call with GL_MODELVIEW the identity: the lights are given in eye space.
void set_lighting(const Scene& scene, size_t object);

}  // namespace pt::llvmpipe
