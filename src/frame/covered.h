// The pixels a frame's polygons cover, for comparing pipetrace's with llvmpipe's in
// bench --scaling, and how far apart the two counts may be.
#pragma once
#include "frame/frame.h"

namespace pt {

struct Coverage {
  long covered = 0;  // pixels some fragment won: depth nearer than the cleared far plane (E19)
  long rim = 0;      // covered pixels with a 4-neighbour uncovered (or off the image): the outline
};
Coverage coverage(const Frame& frame);

// The largest |pipetrace - llvmpipe| covered-pixel difference that is still agreement (see
// covered.cpp for why): rim / 16 + 2.
long coverage_tolerance(const Coverage& c);
// Whether another renderer's count of the same scene's covered pixels agrees with this one.
bool coverage_agrees(const Coverage& ours, long theirs);

}  // namespace pt
