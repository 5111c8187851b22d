// `pipetrace explain`: the history of one pixel from a trace with a pixel window.
#pragma once
#include <string>

namespace pt {

// Prints (as text, or JSON with `json`) every span and fragment that reached pixel (i, j), its
// depth test (E19), its interpolated values and shading terms, and the final colour.
int explain_pixel(const std::string& trace_dir, int i, int j, bool json);

}  // namespace pt
