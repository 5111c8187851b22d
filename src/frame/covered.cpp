// Why pipetrace and llvmpipe may cover different pixels, and by how many.
//
// Both sample coverage at pixel centres, both snap the projected corners to 1/256 pixel (E17;
// llvmpipe's 8 subpixel bits) and both draw a shared edge once (top-left-style fill rules), so
// edges inside the outline cannot change the count: only the silhouette can. There the corners
// differ by at most one subpixel step in x and in y (llvmpipe projects floats, pipetrace
// doubles, and they round to the step differently: nearest against ties-to-even), so an
// outline edge moves by at most sqrt(2)/256 pixel. A pixel changes sides only if its centre
// is that close to the outline: a band of area 2 sqrt(2)/256 L ~ L/90 around an outline L
// pixels long. The outline is in general position (a sphere's, not lined up with the grid), so
// about L/90 centres fall in the band; the tolerance is about five times that, L/16, where the rim
// count (about 0.9 L for a disc) stands for L, plus 2 for centres lying exactly on an outline
// edge, which the two fill rules (y down in pipetrace, up in GL) may decide differently.
#include "frame/covered.h"

#include <cstdlib>

namespace pt {

Coverage coverage(const Frame& f) {
  // E19 clears to the far plane (1) and a fragment is kept only when strictly nearer.
  auto in = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < f.width && y < f.height &&
           f.depth[size_t(y) * f.width + x] < 1.0f;
  };
  Coverage c;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      if (!in(x, y)) continue;
      ++c.covered;
      if (!in(x - 1, y) || !in(x + 1, y) || !in(x, y - 1) || !in(x, y + 1)) ++c.rim;
    }
  return c;
}

long coverage_tolerance(const Coverage& c) { return c.rim / 16 + 2; }

bool coverage_agrees(const Coverage& ours, long theirs) {
  return std::labs(ours.covered - theirs) <= coverage_tolerance(ours);
}

}  // namespace pt
