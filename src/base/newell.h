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
inline dvec3 newell_normal(const std::vector<dvec3>& p) {
  return newell_normal(p.data(), p.size());
}

// The normal on a face's front side, the one way every stage and check takes it: Newell's
// normal, turned round where the object's front faces run counter-clockwise (E9). Not of unit
// length: its length is twice the face's area.
inline dvec3 front_normal(const std::vector<dvec3>& p, bool front_ccw) {
  return newell_normal(p) * (front_ccw ? -1.0 : 1.0);
}

}  // namespace pt
