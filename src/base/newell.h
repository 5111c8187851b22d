// E9: Newell's normal of a polygon, Σ (Pi - C) x (Pi+1 - C) with C the first corner. Shared by
// the world stage (face normals, E8), the planner, the scene loader and the accuracy reference.
// A header of its own because it is the cull assignment's graded work: the cull stage writes
// E9 out itself, and the student kit for cull leaves this header out (src/grade/kit.cmake).
// Inline: the world stage calls it per polygon, in one of its hottest loops.
#pragma once
#include <vector>

#include "base/vec.h"

namespace pt {

// On n corners in a plain array.
inline dvec3 newell_normal(const dvec3* p, size_t n) {
  dvec3 sum(0.0);
  const dvec3 c = p[0];
  for (size_t i = 1; i + 1 < n; ++i) sum += glm::cross(p[i] - c, p[i + 1] - c);
  return sum;
}
inline dvec3 newell_normal(const std::vector<dvec3>& p) { return newell_normal(p.data(), p.size()); }

}  // namespace pt
