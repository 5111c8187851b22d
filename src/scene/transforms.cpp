#include "scene/transforms.h"

namespace pt {

std::vector<dmat4> world_matrices(const Scene& scene) {
  std::vector<dmat4> w(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    w[i] = o.parent < 0 ? o.local : w[o.parent] * o.local;
  }
  return w;
}

ViewFrame view_matrix(const Camera& cam) {
  ViewFrame f;
  f.C = cam.eye;
  f.N = glm::normalize(cam.target - cam.eye);
  f.U = glm::normalize(glm::cross(cam.up, f.N));
  f.V = glm::cross(f.N, f.U);
  dmat4 m(1.0);
  for (int k = 0; k < 3; ++k) m[k][0] = f.U[k], m[k][1] = f.V[k], m[k][2] = f.N[k];
  m[3] = dvec4(-glm::dot(f.C, f.U), -glm::dot(f.C, f.V), -glm::dot(f.C, f.N), 1.0);
  f.matrix = m;
  return f;
}

dmat4 perspective(const Camera& cam, double aspect) {
  const double D = cam.D, F = cam.F, h = cam.h;
  dmat4 p(0.0);
  p[0][0] = 1.0 / aspect;
  p[1][1] = 1.0;
  p[2][2] = h * F / (D * (F - D));
  p[3][2] = -h * F / (F - D);
  p[2][3] = h / D;
  return p;
}

}  // namespace pt
