// The depth test (E18, E19) replayed from a trace's spans, in draw order, as the depth stage does
// it. `explain` uses it to say which polygon a lost fragment lost to (--polygon), and what
// reached a pixel that the trace holds no fragments of (--pixel without --window). A replay is
// trusted only where it reproduces the depth stage's own counts (reproduces()).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "base/json.h"

namespace pt::trace_files {

// The trace's image size, checked: the replay holds a z-buffer of that size, and a hostile
// trace.json could name any. InputError naming the file beyond 2^25 pixels.
std::pair<int, int> replay_image_size(const ojson& manifest, const std::string& dir);

struct ReplayedFragment {
  std::int64_t polygon;
  float z, Z_before;  // E18's z as the buffer stores it, and the Z it was tested against
  bool kept;
};

// What to follow during the replay: one polygon's losses, one pixel's fragments, or both.
struct ReplayFocus {
  std::int64_t polygon = -1;
  int i = -1, j = -1;
};

struct DepthReplay {
  std::map<std::int64_t, std::pair<std::int64_t, std::int64_t>> counts;  // fragments, kept
  // The focus polygon's fragments that lost, by the polygon they lost to (-1: the cleared
  // buffer, the far plane), and its pixels later drawn over, by polygon.
  std::map<std::int64_t, std::int64_t> lost_to, drawn_over_by;
  std::int64_t shown = 0;                  // pixels that show the focus polygon at the end
  std::vector<ReplayedFragment> at_pixel;  // the focus pixel's fragments, in draw order
};

// `spans` are 06-raster.json's records, `depth` is 07-depth.json (its depth_test and format).
DepthReplay replay_depth(const ojson& spans, const ojson& depth, int W, int H, ReplayFocus focus);

// Whether the replay gave polygon p the fragments and kept counts of p's record in `depth`.
bool reproduces(const DepthReplay& r, const ojson& depth, std::int64_t p);

}  // namespace pt::trace_files
