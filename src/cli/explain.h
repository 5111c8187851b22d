// `pipetrace explain`: the history of one pixel from a trace with a pixel window, and the path
// of one polygon.
#pragma once
#include <cstdint>
#include <string>

namespace pt {

// Prints (as text, or JSON with `json`) every span and fragment that reached pixel (i, j), its
// depth test (E19), its interpolated values and shading terms, and the final colour.
int explain_pixel(const std::string& trace_dir, int i, int j, bool json);

// Prints (as text, or JSON with `json`) polygon n's path through the stages as a chain of
// verdicts, each with its equation and numbers, the one that decides it first
// (explain_polygon.cpp).
int explain_polygon(const std::string& trace_dir, int64_t polygon, bool json);

}  // namespace pt
