#include "pipeline/transforms.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pt {

const char* const kPlaneNames[6] = {"left", "right", "bottom", "top", "near", "far"};
const char* const kBoundaryNames[6] = {"w+x", "w-x", "w+y", "w-y", "z", "w-z"};

dmat4 translation(dvec3 t) {
  dmat4 m(1.0);
  m[3] = dvec4(t, 1.0);
  return m;
}

dmat4 scaling(dvec3 s) {
  dmat4 m(1.0);
  m[0][0] = s.x, m[1][1] = s.y, m[2][2] = s.z;
  return m;
}

dmat4 rotation(char axis, double degrees) {
  double r = degrees * std::numbers::pi / 180.0;
  double c = std::cos(r), s = std::sin(r);
  // Exact values at the quarter turns, so a rotate_y of 90 gives 0, not 6e-17.
  if (std::fmod(degrees, 90.0) == 0.0) c = std::round(c), s = std::round(s);
  dmat4 m(1.0);  // m[col][row]
  int i = axis == 'x' ? 1 : 0, j = axis == 'z' ? 1 : 2;  // the two axes that turn
  m[i][i] = c, m[j][j] = c;
  if (axis == 'y') m[j][i] = s, m[i][j] = -s;  // Ry: row 0 = [c,0,s,0], row 2 = [-s,0,c,0]
  else m[j][i] = -s, m[i][j] = s;              // Rx, Rz: [c,-s; s,c]
  return m;
}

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

dmat3 inverse_by_cross_products(const dmat3& m) {
  const dvec3 &m1 = m[0], &m2 = m[1], &m3 = m[2];  // columns
  double det = glm::dot(m1, glm::cross(m2, m3));
  dvec3 r0 = glm::cross(m2, m3), r1 = glm::cross(m3, m1), r2 = glm::cross(m1, m2);
  dmat3 inv;
  for (int c = 0; c < 3; ++c) inv[c] = dvec3(r0[c], r1[c], r2[c]) / det;  // rows r0, r1, r2
  return inv;
}

dmat3 normal_matrix(const dmat4& m) { return glm::transpose(inverse_by_cross_products(dmat3(m))); }

ojson rows(const dmat4& m) {
  ojson r = ojson::array();
  for (int i = 0; i < 4; ++i) r.push_back({m[0][i], m[1][i], m[2][i], m[3][i]});
  return r;
}
ojson rows(const dmat3& m) {
  ojson r = ojson::array();
  for (int i = 0; i < 3; ++i) r.push_back({m[0][i], m[1][i], m[2][i]});
  return r;
}
ojson arr(const dvec3& v) { return {v.x, v.y, v.z}; }
ojson arr(const dvec4& v) { return {v.x, v.y, v.z, v.w}; }

}  // namespace pt
