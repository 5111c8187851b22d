// `pipetrace view`: the web viewer and one trace (or two, compared), served on 127.0.0.1.
#pragma once
#include <functional>
#include <string>

namespace pt {

// The viewer's folder: $PIPETRACE_WEB, else the web/ folder of the source tree it was built from.
std::string web_dir();

// Serves until stopped; calls `ready` with the address once it listens. port 0: a free one.
// compare_dir: "" or a second trace, served under /compare/ and named in the address's #compare=.
int serve_viewer(const std::string& trace_dir, const std::string& compare_dir, int port,
                 const std::function<void(const std::string&)>& ready);

}  // namespace pt
