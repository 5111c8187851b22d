// `pipetrace diff A B`: two traces of one scene (two knob settings, two builds, a student's and
// the reference) compared stage by stage with the grader's tolerances.
#pragma once
#include <string>

namespace pt {

// Prints (as text, or JSON with `json`) where the two traces part (the grader's first
// divergence, A in the reference's place), then per stage how many records differ and the first
// few, then how many pixels of the final image and of the depth buffer differ. With `pictures`
// (a folder), writes colour-diff.png and depth-diff.png there. Returns 0 when nothing differs,
// 1 when something does, 2 when the two cannot be compared (not traces, of different scenes).
int diff_traces(const std::string& a, const std::string& b, const std::string& pictures, bool json);

}  // namespace pt
