#include "bench/timing.h"

#include <algorithm>
#include <chrono>
#include <ctime>

#include "trace/recorder.h"

namespace pt {
namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Samples {
  std::array<std::vector<double>, kStageCount> stage;
  std::vector<double> total, cpu;
};

// One run of one contender; with `into`, its times are kept.
void run_once(Contender& c, Samples* into) {
  TraceFilter everything;
  everything.snapshot_every = 0;  // only the final z-buffer
  Recorder rec = c.trace_dir.empty() ? Recorder() : Recorder(c.trace_dir, everything);
  const double c0 = cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  run_pipeline(*c.scene, *c.plan, rec, c.result);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - c0;
  if (!into) return;
  into->total.push_back(wall);
  into->cpu.push_back(cpu);
  for (int s = 0; s < kStageCount; ++s) into->stage[s].push_back(c.result.seconds[s]);
}

}  // namespace

namespace {
// "3 runs", "1 run".
std::string count(int n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}
}  // namespace

// Short enough for a file's one-line field (the viewer takes at most 400 characters of text).
std::string describe(const TimingMethod& m, int threads) {
  const std::string on = threads > 0 ? count(threads, "thread") : "threads as each row says";
  return "median and spread (range of the runs, from 5 on without the fastest and slowest) of " +
         count(m.runs, "timed run") + " after " + count(m.warmups, "warm-up") +
         "; things timed together take turns round by round, each timed run after an "
         "untimed one of its own; " +
         on +
         "; buffers kept from run to run; the clock covers the stages (and any resolve), not "
         "loading, planning or writing";
}

void time_interleaved(std::vector<Contender>& contenders, const TimingMethod& m,
                      const RunObserver& on_run) {
  for (size_t i = 0; i < contenders.size(); ++i)
    for (int r = 0; r < m.warmups; ++r) {
      run_once(contenders[i], nullptr);
      if (on_run) on_run(i, false);
    }
  std::vector<Samples> samples(contenders.size());
  for (int r = 0; r < m.runs; ++r)
    for (size_t i = 0; i < contenders.size(); ++i) {
      // Right after another contender, the caches hold its data: one untimed run first, so the
      // timed one starts as a renderer's next frame does, whatever ran before it.
      if (contenders.size() > 1) {
        run_once(contenders[i], nullptr);
        if (on_run) on_run(i, false);
      }
      run_once(contenders[i], &samples[i]);
      if (on_run) on_run(i, true);
    }
  for (size_t i = 0; i < contenders.size(); ++i) {
    Timing& t = contenders[i].timing;
    t.total = spread_of(samples[i].total);
    t.cpu = spread_of(samples[i].cpu);
    for (int s = 0; s < kStageCount; ++s) t.stage[s] = spread_of(samples[i].stage[s]);
  }
}

}  // namespace pt
