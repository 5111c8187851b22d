// `pipetrace view`: the web viewer and one trace, served on 127.0.0.1.
#pragma once
#include <functional>
#include <string>

namespace pt {

// The viewer's folder: $PIPETRACE_WEB, else the web/ folder of the source tree it was built from.
std::string web_dir();

// Serves until stopped; calls `ready` with the address once it listens. port 0: a free one.
int serve_viewer(const std::string& trace_dir, int port,
                 const std::function<void(const std::string&)>& ready);

}  // namespace pt
