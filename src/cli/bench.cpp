#include "cli/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include "bench/timing.h"
#include "pipeline/parallel.h"
#include "pipeline/pipeline.h"
#include "pipeline/transforms.h"
#include "scene/sphere.h"

namespace pt {
namespace {

// ---- bench --scaling

// The sphere series: frequencies giving about 1k, 10k, 100k and 1M triangles (20 f^2),
// with Mesa llvmpipe's time for the same draw calls, one thread, 1024 x 1024 (from the issue).
struct SeriesRow {
  int frequency;
  double llvmpipe_cull_ms, llvmpipe_nocull_ms;
};
constexpr SeriesRow kSeries[] = {{7, 3.1, 4.6}, {22, 5.2, 10.1}, {71, 10.5, 24.7}, {224, 48.7, 85.5}};
constexpr int kLlvmpipeSize = 1024;
// A 1M-triangle run takes long enough that a few runs give a steady median.
constexpr size_t kManyTriangles = 500'000;
constexpr int kRunsForMany = 5;

size_t span_pixels(const RasterOut& raster) {
  size_t n = 0;
  for (const Span& s : raster.spans) n += size_t(s.last - s.first + 1);
  return n;
}

// One row's figures: the pipeline's timing (bench/timing.h) and the fragments it wrote.
struct RowTiming {
  Timing timing;
  size_t fragments = 0;  // pixels written by the raster stage (span pixels)
};

RowTiming time_untraced(const Scene& scene, const Plan& plan, int runs) {
  std::vector<Contender> one(1);
  one[0].scene = &scene, one[0].plan = &plan;
  time_interleaved(one, TimingMethod{runs, 1});
  return {one[0].timing, span_pixels(one[0].result.stages.raster)};
}

void print_header(const ScalingOptions& o) {
  std::printf("pipetrace bench --scaling: an icosphere of radius 1, its centre 3 units in front of the eye (D = 1, F = 10,\n"
              "h = 0.5), Gouraud-lit by one point light and ambient (ks > 0), depth-tested; untraced, draw calls only (each\n"
              "scene and plan is built before timing); %u hardware threads. llvmpipe: Mesa's rasterizer, one thread, 1024 x 1024 (issue 6).\n"
              "timing, per row: %s (%d runs for more than %zu triangles)\n\n",
              std::thread::hardware_concurrency(), describe(TimingMethod{o.runs, 1}).c_str(), std::min(o.runs, kRunsForMany), kManyTriangles);
  std::printf("%5s %9s %4s %3s", "size", "triangles", "cull", "thr");
  for (int s = 0; s < kStageCount; ++s) std::printf(" %7s", stage_name(Stage(s)));
  std::printf(" %8s %7s %8s %7s %9s %8s %6s\n", "total ms", "cpu ms", "Mtri/s", "Mfrag/s", "fragments", "llvmpipe", "ratio");
}

void print_row(int size, size_t triangles, bool cull, int threads, const RowTiming& row, double llvmpipe_ms) {
  const Timing& t = row.timing;
  const double total = t.total.median;
  std::printf("%5d %9zu %4s %3d", size, triangles, cull ? "on" : "off", threads);
  for (const Spread& s : t.stage) std::printf(" %7.2f", s.median * 1e3);
  std::printf(" %8.2f %7.2f %7.2f %8.1f %9zu", total * 1e3, t.cpu.median * 1e3, triangles / total / 1e6, row.fragments / total / 1e6,
              row.fragments);
  if (llvmpipe_ms > 0) std::printf(" %8.1f %6.2f\n", llvmpipe_ms, total * 1e3 / llvmpipe_ms);
  else std::printf(" %8s %6s\n", "-", "-");
  std::fflush(stdout);
}

}  // namespace

int run_bench(const Scene& scene, const Plan& plan, int runs) {
  const TimingMethod method{runs, 1};
  std::printf("pipetrace bench: %s, %d x %d, %zu polygons\ntiming: %s\n", scene.file.c_str(), scene.width, scene.height,
              scene.polygon_count(), describe(method).c_str());
  // Traced runs record everything (records, and the final z-buffer) into a scratch folder.
  auto tmp = std::filesystem::temp_directory_path() / ("pipetrace-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(tmp);
  std::vector<Contender> c(2);
  c[0].scene = c[1].scene = &scene, c[0].plan = c[1].plan = &plan;
  c[1].trace_dir = tmp.string();
  time_interleaved(c, method);
  std::filesystem::remove_all(tmp);
  std::printf("%-8s %12s %17s %12s %17s\n", "stage", "untraced ms", "(range)", "traced ms", "(range)");
  auto cell = [](const Spread& s) {
    char q[48];
    std::snprintf(q, sizeof q, "(%.3f-%.3f)", s.min * 1e3, s.max * 1e3);
    std::printf(" %12.3f %17s", s.median * 1e3, q);
  };
  for (int s = 0; s <= kStageCount; ++s) {
    std::printf("%-8s", s < kStageCount ? stage_name(Stage(s)) : "total");
    for (const Contender& k : c) cell(s < kStageCount ? k.timing.stage[s] : k.timing.total);
    std::printf("\n");
  }
  return 0;
}

Scene bench_sphere_scene(int frequency, bool cull, int size) {
  Scene s;
  s.file = "icosphere (bench --scaling)";
  s.width = s.height = size;
  s.background = {0.05, 0.05, 0.08};
  s.camera.eye = {0, 0, 0}, s.camera.target = {0, 0, 1}, s.camera.up = {0, 1, 0};
  s.camera.D = 1, s.camera.F = 10, s.camera.h = 0.5;
  s.shading = Shading::Gouraud;
  s.lights = {{Light::Ambient, {0.15, 0.15, 0.15}}, {Light::Point, {1, 1, 1}, {-3, 4, -2}}};
  Object o;
  o.name = "icosphere", o.path = "bench --scaling";
  o.transform = {{"translate", ojson::array({0, 0, 3}), translation({0, 0, 3})}};
  o.local = o.still = o.transform[0].matrix;
  o.material.colour = {0.9, 0.45, 0.2};
  o.material.ka = 1, o.material.kd = 0.8, o.material.ks = 0.4, o.material.n = 20;
  o.shading = Shading::Gouraud;
  o.cull = cull;
  set_mesh(o, icosphere(1.0, frequency));  // with the sphere's exact normals, carried by the normal matrix (E7)
  s.objects.push_back(std::move(o));
  return s;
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
  print_header(options);
  // One thread, as llvmpipe was timed, and then every thread the machine has.
  std::vector<int> thread_counts{1};
  if (pipeline_threads() > 1) thread_counts.push_back(pipeline_threads());
  for (int size : options.sizes)
    for (const SeriesRow& row : kSeries)
      for (bool cull : {true, false}) {
        const Scene scene = bench_sphere_scene(row.frequency, cull, size);
        Plan plan = make_plan(scene);
        // The scene is depth-tested, as llvmpipe's is. The planner would leave the test
        // out for one closed convex object with culling (seed 000) where it can prove the
        // convexity cheaply (here the 1k sphere): keep it, so every row does the same work.
        plan.depth_test = true;
        const size_t triangles = scene.polygon_count();
        const int runs = triangles > kManyTriangles ? std::min(options.runs, kRunsForMany) : options.runs;
        const double llvmpipe = size == kLlvmpipeSize ? (cull ? row.llvmpipe_cull_ms : row.llvmpipe_nocull_ms) : 0.0;
        for (int threads : thread_counts) {
          set_pipeline_threads(threads);
          print_row(size, triangles, cull, threads, time_untraced(scene, plan, runs), llvmpipe);
        }
      }
  set_pipeline_threads(0);
  return 0;
}

}  // namespace pt
