// bench --scaling's llvmpipe column: runs the comparator pipetrace-llvmpipe (src/llvmpipe/) as a
// child process on one bench row and reads its line of JSON.
#pragma once
#include <optional>
#include <string>

namespace pt {

// Where pipetrace-llvmpipe is: $PIPETRACE_LLVMPIPE if set, else beside this executable
// (/proc/self/exe's folder); nullopt when it is not there (built without OSMesa).
std::optional<std::string> find_llvmpipe();

struct LlvmpipeRun {
  // the timed draws (glClear + glDrawElements + glFinish): bench/spread.h
  double median_ms = 0, low_ms = 0, high_ms = 0;
  long covered_pixels = 0;
  double peak_rss_mib = -1;  // the comparator process's peak resident memory, its mesh included
  std::string renderer;      // GL_RENDERER
  std::string error;         // empty when it ran; else what went wrong, and the times are not set
};

// Runs `exe` on bench_sphere_scene(frequency, cull, size) with LP_NUM_THREADS = threads.
LlvmpipeRun run_llvmpipe(const std::string& exe, int frequency, bool cull, int size, int runs,
                         int threads);

}  // namespace pt
