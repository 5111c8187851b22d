#include "cli/bench.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "pipeline/pipeline.h"

namespace pt {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Per-stage medians (and the total's) over `runs` runs; `dir` empty means tracing off.
std::array<double, kStageCount + 1> measure(const Scene& scene, const Plan& plan, int runs, const std::string& dir) {
  std::array<std::vector<double>, kStageCount + 1> t;
  for (int r = 0; r < runs; ++r) {
    TraceFilter everything;
    everything.snapshot_every = 0;  // only the final z-buffer: snapshots measure the disk, not us
    Recorder rec = dir.empty() ? Recorder() : Recorder(dir, everything);
    RunResult res = run_pipeline(scene, plan, rec);
    double total = 0;
    for (int s = 0; s < kStageCount; ++s) t[s].push_back(res.seconds[s]), total += res.seconds[s];
    t[kStageCount].push_back(total);
  }
  std::array<double, kStageCount + 1> m{};
  for (int s = 0; s <= kStageCount; ++s) m[s] = median(t[s]);
  return m;
}

}  // namespace

int run_bench(const Scene& scene, const Plan& plan, int runs) {
  std::printf("pipetrace bench: %s, %d x %d, %zu polygons, median of %d runs\n", scene.file.c_str(), scene.width,
              scene.height, scene.polygon_count(), runs);
  auto off = measure(scene, plan, runs, "");
  // Traced runs record everything in memory (records and snapshots go to a scratch folder).
  auto tmp = std::filesystem::temp_directory_path() / "pipetrace-bench";
  std::filesystem::create_directories(tmp);
  auto on = measure(scene, plan, runs, tmp.string());
  std::filesystem::remove_all(tmp);
  std::printf("%-8s %12s %12s\n", "stage", "untraced ms", "traced ms");
  for (int s = 0; s <= kStageCount; ++s)
    std::printf("%-8s %12.3f %12.3f\n", s < kStageCount ? stage_name(Stage(s)) : "total", off[s] * 1e3, on[s] * 1e3);
  return 0;
}

}  // namespace pt
