// The vector and matrix types every layer uses (GLM, in doubles), and the one unit-vector rule.
#pragma once
#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace pt {

using glm::dmat3;
using glm::dmat4;
using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

// v / |v|, computed without overflow or underflow (scaled by its largest component first);
// the zero vector for a zero or non-finite v. Inline: the world stage calls it per vertex and
// per polygon, in its hottest loops.
inline dvec3 unit_or_zero(const dvec3& v) {
  // Most vectors: |v|^2 is a normal double, and one square root and one division will do.
  const double d = glm::dot(v, v);
  if (d > 1e-280 && d < 1e280) return v * (1.0 / std::sqrt(d));
  const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (!(m > 0) || !std::isfinite(m)) return dvec3(0.0);
  return glm::normalize(v / m);
}

}  // namespace pt
