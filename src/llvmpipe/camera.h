// pipetrace's camera as GL fixed-function matrices, so that llvmpipe covers the same pixels.
#pragma once
#include "scene/scene.h"

namespace pt::llvmpipe {

// GL_PROJECTION: pipetrace's E10 matrix with its clip z (0 <= z <= w) remapped to GL's
// (-w <= z <= w), so the window depth (z/w + 1)/2 is pipetrace's zs = z/w (E14) again.
dmat4 gl_projection(const Camera& camera, double aspect);

// GL_MODELVIEW for an object: M_view (E6) * M_world (E5), into pipetrace's left-handed eye space.
dmat4 gl_modelview(const Scene& scene, size_t object);

// The GL front face for an object: GL_CW or GL_CCW in window coordinates (see camera.cpp).
unsigned gl_front_face(const Scene& scene, size_t object);

}  // namespace pt::llvmpipe
