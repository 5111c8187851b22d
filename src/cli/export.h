// `pipetrace export DIR FILE.html` (and `trace ... --html FILE.html`): one trace folder as one
// self-contained HTML file, the viewer and the trace inside it, that opens from disk in any
// browser with no server and no network.
#pragma once
#include <cstdint>
#include <string>

namespace pt {

// The largest file export writes unless told otherwise: small enough to attach to a message.
inline constexpr std::int64_t kExportLimitBytes = 32ll << 20;

struct ExportSummary {
  std::int64_t bytes = 0;  // the file written
  int pictures = 0;        // pictures it holds
  int left_out = 0;        // pictures left out to stay within the limit
};

// Writes `file` from the trace folder `dir`: the viewer's template (built from web/ by
// web/export/build.mjs) with the trace's JSON files and as many of its pictures as fit within
// `limit` bytes: the frame first, then each stage's pictures, then the z-buffer snapshots in
// order. InputError when dir is not a single finished trace, when a file it holds is broken, or
// when its JSON alone does not fit.
ExportSummary export_trace(const std::string& dir, const std::string& file, std::int64_t limit);

}  // namespace pt
