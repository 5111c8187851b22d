// `pipetrace trace --batch LIST` (issue 16): many traces in one process, each with the same
// options, so a grader starts the submitted build once per submission rather than once per
// scene (each start costs about 0.35 s and 130 MB, most of it OpenImageIO's).
#pragma once
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace pt {

// LIST's lines: "SCENE<TAB>OUTDIR" each (blank lines skipped). A line without a tab, with an
// empty field, or more than 10000 lines, is an InputError naming LIST and the line.
std::vector<std::pair<std::string, std::string>> read_batch(const std::string& list);

// Traces every line's scene into its folder with `trace_one`, in order. A scene it refuses (an
// InputError) is reported on standard error, naming LIST's line, and the rest go on; the exit
// code is 0 when every scene was traced, else 1.
int run_batch(
    const std::string& list,
    const std::function<void(const std::string& scene, const std::string& out)>& trace_one);

}  // namespace pt
