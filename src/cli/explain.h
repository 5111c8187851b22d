// `pipetrace explain`: what one pixel shows and why, and the path of one polygon.
#pragma once
#include <cstdint>
#include <string>

#include "base/json.h"

namespace pt {

// Prints (as text, or JSON with `json`) a verdict line, every span that covers pixel (i, j) and
// those that come near it (E17), every fragment that reached it with its depth test (E19) and,
// from a trace whose window holds the pixel, its interpolated values and shading terms; then
// the final colour. Without a window the fragments come from the depth test replayed from the
// spans (depth_replay.h).
int explain_pixel(const std::string& trace_dir, int i, int j, bool json);
// The same as JSON, for the viewer's server; InputError naming the file and the fix.
ojson explain_pixel_json(const std::string& trace_dir, int i, int j);

// Prints (as text, or JSON with `json`) polygon n's path through the stages as a chain of
// verdicts, each with its equation and numbers, the one that decides it first
// (explain_polygon.cpp).
int explain_polygon(const std::string& trace_dir, int64_t polygon, bool json);
// The same as JSON, for the viewer's server and the exported file.
ojson explain_polygon_json(const std::string& trace_dir, int64_t polygon);

}  // namespace pt
