// Bicubic Bezier patches: 16 control points P[i][j] (i along u, j along v, stored row by row as
// P[4 i + j]), the surface S(u, v) = sum_ij B_i(u) B_j(v) P_ij with the cubic Bernstein
// polynomials B_0 = (1-t)^3, B_1 = 3t(1-t)^2, B_2 = 3t^2(1-t), B_3 = t^3, for u, v in [0, 1].
#pragma once
#include <array>

#include <glm/glm.hpp>

namespace pt {

using Patch = std::array<glm::dvec3, 16>;

struct PatchPoint {
  glm::dvec3 p;  // S(u, v)
  // the partial derivatives dS/du, dS/dv; their cross product is normal to the surface
  glm::dvec3 du, dv;
};

PatchPoint eval_patch(const Patch& P, double u, double v);

}  // namespace pt
