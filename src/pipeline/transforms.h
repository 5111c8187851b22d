// The lecture's matrices, built one way and used by every stage and the planner.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "scene/scene.h"

namespace pt {

dmat4 translation(dvec3 t);                // E2
dmat4 scaling(dvec3 s);                    // E3
dmat4 rotation(char axis, double degrees); // E4, axis 'x', 'y' or 'z'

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

// E8: the inverse of a 3x3 matrix from cross products of its columns, and E7's normal matrix.
dmat3 inverse_by_cross_products(const dmat3& m);
dmat3 normal_matrix(const dmat4& m);  // (M3^-1)^T

// v / |v|, computed without overflow or underflow (scaled by its largest component first);
// the zero vector for a zero or non-finite v. Inline: the world stage calls it per vertex and
// per polygon (a call each cost ~10% of that stage).
inline dvec3 unit_or_zero(const dvec3& v) {
  // Most vectors: |v|^2 is a normal double, and one square root and one division will do.
  const double d = glm::dot(v, v);
  if (d > 1e-280 && d < 1e280) return v * (1.0 / std::sqrt(d));
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return dvec3(0.0);
  return glm::normalize(v / m);
}

// E11: the six boundary values, in the lecture's order (left, right, bottom, top, near, far).
struct Boundaries {
  double b[6];
};
inline Boundaries boundaries(const dvec4& p) {
  return {{p.w + p.x, p.w - p.x, p.w + p.y, p.w - p.y, p.z, p.w - p.z}};
}
// E11's signs: bit k set where boundary k above is negative (the point is outside plane k).
// Written out plane by plane (the same sums as boundaries()): a loop over b[k] here drew a
// false out-of-bounds report from GCC 12's -fsanitize=undefined once unrolled.
inline uint8_t outside_bits(const dvec4& p) {
  return uint8_t((p.w + p.x < 0) | (p.w - p.x < 0) << 1 | (p.w + p.y < 0) << 2 | (p.w - p.y < 0) << 3 | (p.z < 0) << 4 |
                 (p.w - p.z < 0) << 5);
}
extern const char* const kPlaneNames[6];
// Each plane's boundary value as boundaries() computes it: w+x, w-x, w+y, w-y, z, w-z (E11).
extern const char* const kBoundaryNames[6];

// Matrices and vectors for the trace: matrices row by row, as the lecture writes them.
ojson rows(const dmat4& m);
ojson rows(const dmat3& m);
ojson arr(const dvec3& v);
ojson arr(const dvec4& v);

}  // namespace pt
