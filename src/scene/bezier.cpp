#include "scene/bezier.h"

namespace pt {
namespace {

// The four cubic Bernstein polynomials at t, and their derivatives.
void bernstein(double t, double b[4], double d[4]) {
  const double s = 1 - t;
  b[0] = s * s * s, b[1] = 3 * t * s * s, b[2] = 3 * t * t * s, b[3] = t * t * t;
  d[0] = -3 * s * s, d[1] = 3 * s * s - 6 * t * s, d[2] = 6 * t * s - 3 * t * t, d[3] = 3 * t * t;
}

}  // namespace

PatchPoint eval_patch(const Patch& P, double u, double v) {
  double bu[4], du[4], bv[4], dv[4];
  bernstein(u, bu, du);
  bernstein(v, bv, dv);
  PatchPoint r{glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const glm::dvec3& c = P[4 * i + j];
      r.p += bu[i] * bv[j] * c;
      r.du += du[i] * bv[j] * c;
      r.dv += bu[i] * dv[j] * c;
    }
  return r;
}

}  // namespace pt
