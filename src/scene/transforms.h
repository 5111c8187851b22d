// The scene's matrices, built one way and used by every stage and the planner: each object's
// world matrix (E5), the camera's view (E6) and its perspective (E10). The matrices that need
// only numbers (E2-E4, E7, E8) are in base/matrices.h.
#pragma once
#include <vector>

#include "base/matrices.h"
#include "scene/scene.h"

namespace pt {

// E5: every object's model -> world matrix, M_world = M_parent_world * M_local.
std::vector<dmat4> world_matrices(const Scene& scene);

// E6: world -> eye, with the camera's axes.
struct ViewFrame {
  dvec3 C, U, V, N;
  dmat4 matrix;
};
ViewFrame view_matrix(const Camera& cam);

// E10: eye -> clip. `aspect` a = W / H widens the view plane.
dmat4 perspective(const Camera& cam, double aspect);

}  // namespace pt
