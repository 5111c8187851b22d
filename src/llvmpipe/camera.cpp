// Matching pipetrace's camera (src/scene/transforms.cpp, src/pipeline/screen.cpp):
//
// E10 takes the left-handed eye space (x right, y up, z away from the eye) straight to clip
// space; GL does not care which way eye z points, so GL_PROJECTION is E10 itself with only the
// z row changed: pipetrace clips 0 <= z <= w, GL -w <= z <= w, so GL's z is 2 z - w.
//
// E15 puts pixel x at (x/w + 1)/2 W, as glViewport(0, 0, W, H) does, and pixel y at
// (1 - y/w)/2 H counted from the top row, where GL counts (y/w + 1)/2 H from the bottom row. Both
// sample at pixel centres (i + 1/2), so pipetrace's row r is GL's row H - 1 - r: the very same
// pixels are covered, GL's buffer holding the image bottom row first.
#include "llvmpipe/camera.h"

#include <GL/gl.h>

#include "scene/transforms.h"

namespace pt::llvmpipe {

dmat4 gl_projection(const Camera& camera, double aspect) {
  dmat4 p = perspective(camera, aspect);                        // E10; glm's p[column][row]
  for (int c = 0; c < 4; ++c) p[c][2] = 2 * p[c][2] - p[c][3];  // row z := 2 z - w
  return p;
}

dmat4 gl_modelview(const Scene& scene, size_t object) {
  return view_matrix(scene.camera).matrix * world_matrices(scene)[object];
}

// E9 keeps a polygon whose corners run clockwise seen from the eye (front_ccw: counter-
// clockwise), turned round for a mirrored object (det M_world < 0). Seen from the eye with
// y up and x right is how the GL window shows it too (y up, x right), so the same winding.
unsigned gl_front_face(const Scene& scene, size_t object) {
  const bool mirrored = glm::determinant(dmat3(world_matrices(scene)[object])) < 0;
  return scene.objects[object].front_ccw != mirrored ? GL_CCW : GL_CW;
}

}  // namespace pt::llvmpipe
