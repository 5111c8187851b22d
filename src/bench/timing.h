// The one way every bench command times the pipeline (bench, bench --accuracy, bench --scaling),
// so that one piece of work gets one time whichever command measures it:
// - each contender (a scene and plan, traced or not) keeps its own buffers from run to run, as a
//   renderer keeps them between frames: a fresh RunResult per run would time the allocator and
//   the kernel's first touch of every page instead of the stages, and more so for whichever
//   contender runs first (glibc raises its mmap threshold as big blocks are freed);
// - every contender runs `warmups` untimed rounds first, then `runs` timed rounds, interleaved
//   round by round (A B C ... A B C ...), so that drift in the machine's speed (clock, other
//   programs) falls on every contender alike rather than on whichever ran first or last; and
//   each timed run follows an untimed run of its own, so that it finds its own data in the
//   caches (as a renderer's next frame does) rather than whatever the one before left there;
// - the clock covers one run_pipeline call (every stage, and the resolve of several samples);
//   the scene, the plan and, when traced, making the recorder happen before it starts;
// - each figure is reported as the median over the timed runs and its spread (bench/spread.h).
#pragma once
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "bench/spread.h"
#include "run/pipeline.h"

namespace pt {

struct TimingMethod {
  int runs = 9;     // timed rounds
  int warmups = 1;  // untimed rounds before them
};
// Told after every run: which contender, and whether it was timed (tests/test_timing.cpp checks
// the order with it).
using RunObserver = std::function<void(size_t contender, bool timed)>;
// One sentence for a bench's header: what was timed and how, on `threads` threads (0: as each
// row of the table says).
std::string describe(const TimingMethod& method, int threads);

struct Timing {
  std::array<Spread, kStageCount> stage;  // seconds per stage (RunResult::seconds)
  Spread total;                           // seconds of the whole run_pipeline call
  Spread cpu;                             // the process's CPU seconds in that call, all threads
};

// One thing to time. `trace_dir` empty: untraced; else each run records everything into it
// (no z-buffer snapshots but the last: those would time the disk).
struct Contender {
  const Scene* scene = nullptr;
  const Plan* plan = nullptr;
  std::string trace_dir;
  RunResult result;  // the last run's outputs, refilled by the next run
  Timing timing;     // filled by time_interleaved
};

// Times every contender by the method above; fills each one's `timing` and leaves its last run's
// outputs in `result`.
void time_interleaved(std::vector<Contender>& contenders, const TimingMethod& method,
                      const RunObserver& on_run = {});

}  // namespace pt
