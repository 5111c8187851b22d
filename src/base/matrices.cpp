#include "base/matrices.h"

#include <cmath>
#include <numbers>

namespace pt {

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
  dmat4 m(1.0);                                          // m[col][row]
  int i = axis == 'x' ? 1 : 0, j = axis == 'z' ? 1 : 2;  // the two axes that turn
  m[i][i] = c, m[j][j] = c;
  if (axis == 'y')
    m[j][i] = s, m[i][j] = -s;  // Ry: row 0 = [c,0,s,0], row 2 = [-s,0,c,0]
  else
    m[j][i] = -s, m[i][j] = s;  // Rx, Rz: [c,-s; s,c]
  return m;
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

}  // namespace pt
