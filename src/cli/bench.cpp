#include "cli/bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include <unistd.h>

#include "base/parallel.h"
#include "bench/memory.h"
#include "bench/timing.h"
#include "cli/llvmpipe.h"
#include "frame/covered.h"
#include "run/pipeline.h"
#include "scene/bench_sphere.h"

namespace pt {
namespace {

// ---- bench --scaling

// The sphere series: frequencies giving about 1k, 10k, 100k and 1M triangles (20 f^2).
// llvmpipe is measured on each row in the same run (cli/llvmpipe.h), never quoted.
constexpr int kSeries[] = {7, 22, 71, 224};

// A 1M-triangle run takes long enough that a few runs give a steady median.
constexpr size_t kManyTriangles = 500'000;
constexpr int kRunsForMany = 5;

size_t span_pixels(const RasterOut& raster) {
  size_t n = 0;
  for (const Span& s : raster.spans) n += size_t(s.last - s.first + 1);
  return n;
}

// One row's figures: the pipeline's timing (bench/timing.h), the fragments it wrote and the
// pixels its image covers (counted after the timed runs, from the last one's frame), and the
// process's peak resident memory while it ran, the scene included (built before, and resident).
struct RowTiming {
  Timing timing;
  size_t fragments = 0;  // pixels written by the raster stage (span pixels)
  Coverage covered;
  double peak_mib = -1;
};

RowTiming time_untraced(const Scene& scene, const Plan& plan, int runs) {
  reset_peak_rss();
  std::vector<Contender> one(1);
  one[0].scene = &scene, one[0].plan = &plan;
  time_interleaved(one, TimingMethod{runs, 1});
  const double peak = peak_rss_mib();
  return {one[0].timing, span_pixels(one[0].result.stages.raster), coverage(one[0].result.frame),
          peak};
}

std::string mib(double m) {
  return m < 0 ? std::string("-") : std::to_string(long(std::lround(m)));
}

void print_header(const ScalingOptions& o, const std::optional<std::string>& llvmpipe) {
  std::printf(
      "pipetrace bench --scaling: an icosphere of radius 1, its centre 3 units in front of the eye (D = 1, F = 10,\n"
      "h = 0.5), Gouraud-lit by one point light and ambient (ks > 0), depth-tested; untraced, draw calls only (each\n"
      "scene and plan is built before timing); %u hardware threads. peak MB: this process's peak resident memory\n"
      "during the row (/proc/self/status VmHWM, reset before it), the scene included.\n"
      "timing, per row: %s (%d %s for more than %zu triangles)\n",
      std::thread::hardware_concurrency(), describe(TimingMethod{o.runs, 1}, 0).c_str(),
      std::min(o.runs, kRunsForMany), std::min(o.runs, kRunsForMany) == 1 ? "run" : "runs",
      kManyTriangles);
  if (llvmpipe)
    std::printf(
        "llvmpipe: Mesa's llvmpipe (OSMesa) drawing the same scene right after pipetrace, LP_NUM_THREADS = thr,\n"
        "the same runs (glClear + glDrawElements + glFinish); LP_NUM_THREADS = 1 is one rasterizer thread beside\n"
        "the one that draws; ratio = pipetrace total / llvmpipe (medians); covered: pixels covered by pipetrace and\n"
        "by llvmpipe, agreeing within rim/16 + 2 (src/frame/covered.cpp); llvm MB: its process's peak resident\n"
        "memory (its own VmHWM: the scene, its mesh, the GL context). Comparator:\n"
        "%s\n\n",
        llvmpipe->c_str());
  else
    std::printf("llvmpipe: not measured (%s)\n\n",
                o.llvmpipe ? "pipetrace-llvmpipe was not built: install libosmesa6-dev and rebuild"
                           : "--no-llvmpipe");
  std::printf("%5s %9s %4s %3s", "size", "triangles", "cull", "thr");
  for (int s = 0; s < kStageCount; ++s) std::printf(" %7s", stage_name(Stage(s)));
  std::printf(" %8s %15s %7s %8s %7s %9s %7s %8s %15s %6s %8s %8s %5s %7s\n", "total ms",
              "(spread)", "cpu ms", "Mtri/s", "Mfrag/s", "fragments", "peak MB", "llvmpipe",
              "(spread)", "ratio", "covered", "llvm cov", "agree", "llvm MB");
}

// llvmpipe's columns: its median, the ratio, both covered-pixel counts and whether they agree.
void print_llvmpipe(double total, const Coverage& ours, const std::optional<LlvmpipeRun>& llvm) {
  if (!llvm || !llvm->error.empty()) {
    std::printf(" %8s %15s %6s %8ld %8s %5s %7s\n", "-", "-", "-", ours.covered, "-", "-", "-");
    return;
  }
  const bool agree = coverage_agrees(ours, llvm->covered_pixels);
  const Spread ms{llvm->median_ms, llvm->low_ms, llvm->high_ms};
  std::printf(" %8.2f %15s %6.2f %8ld %8ld %5s %7s\n", ms.median, range_text(ms, 1, 2).c_str(),
              total * 1e3 / ms.median, ours.covered, llvm->covered_pixels, agree ? "yes" : "NO",
              mib(llvm->peak_rss_mib).c_str());
}

void print_row(int size, size_t triangles, bool cull, int threads, const RowTiming& row,
               const std::optional<LlvmpipeRun>& llvm) {
  const Timing& t = row.timing;
  const double total = t.total.median;
  std::printf("%5d %9zu %4s %3d", size, triangles, cull ? "on" : "off", threads);
  for (const Spread& s : t.stage) std::printf(" %7.2f", s.median * 1e3);
  std::printf(" %8.2f %15s %7.2f %7.2f %8.1f %9zu %7s", total * 1e3,
              range_text(t.total, 1e3, 2).c_str(), t.cpu.median * 1e3, triangles / total / 1e6,
              row.fragments / total / 1e6, row.fragments, mib(row.peak_mib).c_str());
  print_llvmpipe(total, row.covered, llvm);
  std::fflush(stdout);
}

}  // namespace

int run_bench(const Scene& scene, const Plan& plan, int runs) {
  const TimingMethod method{runs, 1};
  std::printf("pipetrace bench: %s, %d x %d, %zu polygons\ntiming: %s\n", scene.file.c_str(),
              scene.width, scene.height, scene.polygon_count(),
              describe(method, pipeline_threads()).c_str());
  // Traced runs record everything (records, and the final z-buffer) into a scratch folder.
  auto tmp =
      std::filesystem::temp_directory_path() / ("pipetrace-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(tmp);
  std::vector<Contender> c(2);
  c[0].scene = c[1].scene = &scene, c[0].plan = c[1].plan = &plan;
  c[1].trace_dir = tmp.string();
  time_interleaved(c, method);
  std::filesystem::remove_all(tmp);
  std::printf("%-8s %12s %17s %12s %17s\n", "stage", "untraced ms", "(spread)", "traced ms",
              "(spread)");
  auto cell = [](const Spread& s) {
    std::printf(" %12.3f %17s", s.median * 1e3, range_text(s, 1e3).c_str());
  };
  for (int s = 0; s <= kStageCount; ++s) {
    std::printf("%-8s", s < kStageCount ? stage_name(Stage(s)) : "total");
    for (const Contender& k : c) cell(s < kStageCount ? k.timing.stage[s] : k.timing.total);
    std::printf("\n");
  }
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
      throw InputError(
          "--sizes: \"" + s +
          "\" is not an image size from 16 to 8192 pixels; write e.g. --sizes 256,512,1024");
    o.sizes.push_back(v);
    at = comma + 1;
  }
  return o;
}

int run_scaling_bench(const ScalingOptions& options) {
  const std::optional<std::string> llvmpipe = options.llvmpipe ? find_llvmpipe() : std::nullopt;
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
        const int runs =
            triangles > kManyTriangles ? std::min(options.runs, kRunsForMany) : options.runs;
        for (int threads : thread_counts) {
          set_pipeline_threads(threads);
          const RowTiming t = time_untraced(scene, plan, runs);
          std::optional<LlvmpipeRun> llvm;
          if (llvmpipe) llvm = run_llvmpipe(*llvmpipe, frequency, cull, size, runs, threads);
          if (llvm && !llvm->error.empty())
            std::fprintf(stderr, "pipetrace bench: llvmpipe not measured: %s\n",
                         llvm->error.c_str());
          if (llvm && llvm->error.empty()) renderer = llvm->renderer;
          print_row(size, triangles, cull, threads, t, llvm);
        }
      }
  set_pipeline_threads(0);
  if (!renderer.empty()) std::printf("\nllvmpipe's GL_RENDERER: %s\n", renderer.c_str());
  return 0;
}

}  // namespace pt
