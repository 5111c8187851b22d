// E11: a clip-space point's six boundary values, one per plane of the clip volume
// -w <= x, y <= w, 0 <= z <= w. Shared by the clip stage, the planner, the pictures and the grader.
#pragma once
#include <cstdint>

#include "base/vec.h"

namespace pt {

// The six boundary values, in the lecture's order (left, right, bottom, top, near, far).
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
  return uint8_t((p.w + p.x < 0) | (p.w - p.x < 0) << 1 | (p.w + p.y < 0) << 2 |
                 (p.w - p.y < 0) << 3 | (p.z < 0) << 4 | (p.w - p.z < 0) << 5);
}
extern const char* const kPlaneNames[6];
// Each plane's boundary value as boundaries() computes it: w+x, w-x, w+y, w-y, z, w-z (E11).
extern const char* const kBoundaryNames[6];

}  // namespace pt
