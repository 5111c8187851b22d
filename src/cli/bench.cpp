#include "cli/bench.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "frame/covered.h"
#include "cli/llvmpipe.h"
#include "pipeline/parallel.h"
#include "pipeline/pipeline.h"
#include "pipeline/transforms.h"
#include "scene/sphere.h"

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

// ---- bench --scaling

// The sphere series: frequencies giving about 1k, 10k, 100k and 1M triangles (20 f^2).
// llvmpipe is measured on each row in the same run (cli/llvmpipe.h), never quoted.
constexpr int kSeries[] = {7, 22, 71, 224};

// A 1M-triangle run takes long enough that a few runs give a steady median.
constexpr size_t kManyTriangles = 500'000;
constexpr int kRunsForMany = 5;

struct Timing {
  std::array<double, kStageCount> stage{};  // median seconds per stage
  double total = 0;                         // median wall time of the whole run_pipeline call
  double cpu = 0;                           // median CPU time of the process in that call, all threads
  size_t fragments = 0;                     // pixels written by the raster stage (span pixels)
};

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

size_t span_pixels(const RasterOut& raster) {
  size_t n = 0;
  for (const Span& s : raster.spans) n += size_t(s.last - s.first + 1);
  return n;
}

// Untraced runs of the same scene and plan: only the pipeline is timed, the scene is built.
Timing time_untraced(const Scene& scene, const Plan& plan, int runs) {
  std::array<std::vector<double>, kStageCount> stage;
  std::vector<double> total, cpu;
  Timing out;
  Recorder off;
  RunResult result;  // kept from run to run, as a renderer keeps its buffers between frames
  for (int r = 0; r <= runs; ++r) {  // run 0 warms up (allocates and first touches the buffers), not counted
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    run_pipeline(scene, plan, off, result);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r == 0) {
      out.fragments = span_pixels(result.stages.raster);
      continue;
    }
    total.push_back(seconds);
    cpu.push_back(cpu_seconds() - c0);
    for (int s = 0; s < kStageCount; ++s) stage[s].push_back(result.seconds[s]);
  }
  out.total = median(total);
  out.cpu = median(cpu);
  for (int s = 0; s < kStageCount; ++s) out.stage[s] = median(stage[s]);
  return out;
}

void print_header(const ScalingOptions& o, const std::optional<std::string>& llvmpipe) {
  std::printf("pipetrace bench --scaling: an icosphere of radius 1, its centre 3 units in front of the eye (D = 1, F = 10,\n"
              "h = 0.5), Gouraud-lit by one point light and ambient (ks > 0), depth-tested; untraced, draw calls only (each\n"
              "scene and plan is built before timing); per row the median of %d runs after one warm-up run (%d for more than\n"
              "%zu triangles); %u hardware threads.\n",
              o.runs, std::min(o.runs, kRunsForMany), kManyTriangles, std::thread::hardware_concurrency());
  if (llvmpipe)
    std::printf("llvmpipe: Mesa's llvmpipe (OSMesa) drawing the same scene right after pipetrace, LP_NUM_THREADS = thr,\n"
                "the same runs (glClear + glDrawElements + glFinish); ratio = pipetrace total / llvmpipe; covered: pixels\n"
                "covered by pipetrace and by llvmpipe, agreeing within rim/16 + 2 (src/frame/covered.cpp). Comparator:\n"
                "%s\n\n",
                llvmpipe->c_str());
  else
    std::printf("llvmpipe: not measured (pipetrace-llvmpipe was not built: install libosmesa6-dev and rebuild)\n\n");
  std::printf("%5s %9s %4s %3s", "size", "triangles", "cull", "thr");
  for (int s = 0; s < kStageCount; ++s) std::printf(" %7s", stage_name(Stage(s)));
  std::printf(" %8s %7s %8s %7s %9s %8s %6s %8s %8s %5s\n", "total ms", "cpu ms", "Mtri/s", "Mfrag/s", "fragments", "llvmpipe",
              "ratio", "covered", "llvm cov", "agree");
}

// llvmpipe's columns: its median, the ratio, both covered-pixel counts and whether they agree.
void print_llvmpipe(const Timing& t, const Coverage& ours, const std::optional<LlvmpipeRun>& llvm) {
  if (!llvm || !llvm->error.empty()) {
    std::printf(" %8s %6s %8ld %8s %5s\n", "-", "-", ours.covered, "-", "-");
    return;
  }
  const bool agree = coverage_agrees(ours, llvm->covered_pixels);
  std::printf(" %8.2f %6.2f %8ld %8ld %5s\n", llvm->median_ms, t.total * 1e3 / llvm->median_ms, ours.covered,
              llvm->covered_pixels, agree ? "yes" : "NO");
}

void print_row(int size, size_t triangles, bool cull, int threads, const Timing& t, const Coverage& ours,
               const std::optional<LlvmpipeRun>& llvm) {
  std::printf("%5d %9zu %4s %3d", size, triangles, cull ? "on" : "off", threads);
  for (double s : t.stage) std::printf(" %7.2f", s * 1e3);
  std::printf(" %8.2f %7.2f %7.2f %8.1f %9zu", t.total * 1e3, t.cpu * 1e3, triangles / t.total / 1e6, t.fragments / t.total / 1e6,
              t.fragments);
  print_llvmpipe(t, ours, llvm);
  std::fflush(stdout);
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

ScalingOptions scaling_options(int runs, const std::string& sizes) {
  ScalingOptions o;
  o.runs = runs;
  if (sizes.empty()) return o;
  o.sizes.clear();
  size_t at = 0;
  while (at <= sizes.size()) {
    const size_t comma = std::min(sizes.find(',', at), sizes.size());
    const std::string s = sizes.substr(at, comma - at);
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size() || v < 16 || v > 8192)
      throw InputError("--sizes: \"" + s + "\" is not an image size from 16 to 8192 pixels; write e.g. --sizes 256,512,1024");
    o.sizes.push_back(v);
    at = comma + 1;
  }
  return o;
}

int run_scaling_bench(const ScalingOptions& options) {
  const std::optional<std::string> llvmpipe = find_llvmpipe();
  print_header(options, llvmpipe);
  // One thread, and then every thread the machine has; llvmpipe on as many (LP_NUM_THREADS).
  std::vector<int> thread_counts{1};
  if (pipeline_threads() > 1) thread_counts.push_back(pipeline_threads());
  std::string renderer;
  for (int size : options.sizes)
    for (int frequency : kSeries)
      for (bool cull : {true, false}) {
        const Scene scene = bench_sphere_scene(frequency, cull, size);
        Plan plan = make_plan(scene);
        // The scene is depth-tested, as llvmpipe's is. The planner would leave the test
        // out for one closed convex object with culling (seed 000) where it can prove the
        // convexity cheaply (here the 1k sphere): keep it, so every row does the same work.
        plan.depth_test = true;
        const size_t triangles = scene.polygon_count();
        const int runs = triangles > kManyTriangles ? std::min(options.runs, kRunsForMany) : options.runs;
        // The covered pixels, from one more run outside the timed ones (any thread count draws the same image).
        Recorder off;
        const Coverage ours = coverage(run_pipeline(scene, plan, off).frame);
        for (int threads : thread_counts) {
          set_pipeline_threads(threads);
          const Timing t = time_untraced(scene, plan, runs);
          std::optional<LlvmpipeRun> llvm;
          if (llvmpipe) llvm = run_llvmpipe(*llvmpipe, frequency, cull, size, runs, threads);
          if (llvm && !llvm->error.empty()) std::fprintf(stderr, "pipetrace bench: llvmpipe not measured: %s\n", llvm->error.c_str());
          if (llvm && llvm->error.empty()) renderer = llvm->renderer;
          print_row(size, triangles, cull, threads, t, ours, llvm);
        }
      }
  set_pipeline_threads(0);
  if (!renderer.empty()) std::printf("\nllvmpipe's GL_RENDERER: %s\n", renderer.c_str());
  return 0;
}

}  // namespace pt
