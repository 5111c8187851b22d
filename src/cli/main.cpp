// The `pipetrace` command: render, trace and bench a scene.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>

#include <malloc.h>

#include "accuracy/bench.h"
#include "base/parallel.h"
#include "cli/batch.h"
#include "cli/bench.h"
#include "cli/diff.h"
#include "cli/explain.h"
#include "cli/export.h"
#include "cli/frames.h"
#include "cli/output.h"
#include "cli/view.h"
#include "grade/cli.h"
#include "report/trace_folder.h"
#include "robust/hard_cases.h"
#include "run/pipeline.h"
#include "scene/knobs.h"
#include "scene/load.h"

namespace fs = std::filesystem;
using namespace pt;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, sep);) out.push_back(part);
  return out;
}

long long parse_int(const std::string& s, const std::string& option) {
  size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used != s.size() || s.empty())
    throw InputError(option + ": \"" + s + "\" is not a whole number");
  return v;
}

// Without --snapshot-every, a z-buffer snapshot after every polygon, but no more than about
// kDefaultSnapshots of them: a 2k-polygon scene would spend most of its trace writing a
// thousand snapshots nobody steps through one by one (--snapshot-every 1 still does).
constexpr size_t kDefaultSnapshots = 200;
const int kBenchRuns = TimingMethod{}.runs;  // every bench's timed runs unless --runs says
int default_snapshot_every(size_t polygons) {
  return int(std::max<size_t>(1, (polygons + kDefaultSnapshots - 1) / kDefaultSnapshots));
}

TraceFilter make_filter(const std::string& stages, const std::string& polygons,
                        const std::string& window, int every) {
  TraceFilter f;
  if (!stages.empty()) {
    f.stages.fill(false);
    for (const std::string& name : split(stages, ',')) {
      auto s = stage_from_name(name);
      if (!s)
        throw InputError("--stages: unknown stage \"" + name +
                         "\"; stages are world,eye,cull,clip,screen,raster,depth,shade");
      f.stages[int(*s)] = true;
    }
  }
  if (!polygons.empty()) {
    f.polygons.emplace();
    for (const std::string& p : split(polygons, ',')) {
      long long v = parse_int(p, "--polygons");
      if (v < 0 || v > UINT32_MAX) throw InputError("--polygons: " + p + " is not a polygon id");
      f.polygons->insert(uint32_t(v));
    }
  }
  if (!window.empty()) {
    auto parts = split(window, ',');
    if (parts.size() != 4)
      throw InputError("--window: expected x0,y0,x1,y1 (pixels x0 <= i < x1, y0 <= j < y1)");
    std::array<int, 4> w{};
    for (int k = 0; k < 4; ++k) {
      const long long v = parse_int(parts[k], "--window");
      if (v < 0 || v > kMaxImageSide)
        throw InputError("--window: " + parts[k] + " is outside 0 to " +
                         std::to_string(kMaxImageSide));
      w[k] = int(v);
    }
    if (w[2] <= w[0] || w[3] <= w[1])
      throw InputError("--window: x1 must exceed x0 and y1 must exceed y0");
    f.window = w;
  }
  if (every < 0) throw InputError("--snapshot-every: must be 0 (only the final z-buffer) or more");
  f.snapshot_every = every;
  return f;
}

// The suite as a table: a case per row, an arithmetic per column; exit 1 if exact breaks any.
int print_hard_cases() {
  const Arithmetic modes[] = {Arithmetic::Exact, Arithmetic::Float, Arithmetic::Double};
  bool exact_ok = true;
  std::printf("%-24s %-8s %-8s %-8s\n", "case", "exact", "float", "double");
  std::vector<std::string> details;
  for (const std::string& id : hard_case_ids()) {
    std::printf("%-24s", id.c_str());
    for (Arithmetic a : modes) {
      HardCaseResult r = run_hard_case(id, a);
      if (a == Arithmetic::Exact) exact_ok &= r.holds;
      std::printf(" %-8s", r.holds ? "holds" : "BREAKS");
      details.push_back(id + " [" + to_string(a) + "]: " + r.property + ": " + r.detail);
    }
    std::printf("\n");
  }
  std::printf("\n");
  for (const std::string& d : details) std::printf("%s\n", d.c_str());
  std::printf(
      "\ndepth precision (case 8): smallest separation of two parallel planes kept in order\n");
  std::printf("%-8s %8s %8s %8s %14s %14s\n", "format", "D", "F", "ze", "measured", "E14 predicts");
  for (const DepthPrecisionRow& r : depth_precision_table())
    std::printf("%-8s %8g %8g %8g %14.6g %14.6g\n", to_string(r.format), r.D, r.F, r.ze,
                r.smallest_separation, r.predicted);
  return exact_ok ? 0 : 1;
}

// --window all: every pixel of this scene's image (a batch's scenes differ in size).
std::string window_for(const std::string& window, const Scene& scene) {
  return window == "all" ? "0,0," + std::to_string(scene.width) + "," + std::to_string(scene.height)
                         : window;
}

void apply_knobs(Scene& scene, std::map<std::string, std::string>& knob) {
  for (const std::string& name : knob_names())  // CLI11 has checked the names
    if (!knob[name].empty()) set_knob(scene, name, knob[name]);
}

void trace_into(const Scene& scene, const Plan& plan, const TraceFilter& filter,
                const std::string& out_dir, bool pictures) {
  prepare_output(out_dir);
  Recorder rec(out_dir, filter);
  RunResult r = run_pipeline(scene, plan, rec);
  write_trace(scene, plan, r, rec, pictures);
}

// export and trace --html: the file, and what it holds.
int write_export(const std::string& dir, const std::string& file, std::int64_t limit) {
  const ExportSummary s = export_trace(dir, file, limit);
  std::cout << "html: " << file << " (" << (s.bytes + (1 << 19)) / (1 << 20) << " MB, "
            << s.pictures << " pictures";
  if (s.left_out)
    std::cout << "; " << s.left_out << " left out to stay under " << (limit >> 20)
              << " MB: raise pipetrace export's --limit-mb to hold them";
  std::cout << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // One malloc arena for every thread. The stages' threads make few, large buffers (a range of
  // polygons' spans, a band of rows); in an arena of their own, what they freed stayed resident
  // (glibc trims a thread's arena only from its top): 23 MB after bench --scaling's smaller rows.
  // They allocate too seldom to wait on each other for it.
  mallopt(M_ARENA_MAX, 1);
  CLI::App app{"pipetrace: the classical rendering pipeline, one visible step at a time"};
  app.require_subcommand(1);
  std::string scene_path, out_dir, stages, polygons, window;
  // -1 and 0 until given; then snapshot_default() decides, and each bench its runs
  int every = -1, runs = 0;
  bool full = false;

  auto* render =
      app.add_subcommand("render", "render SCENE into DIR: colour.png, depth.exr, depth.png");
  auto* trace =
      app.add_subcommand("trace", "render SCENE and write a trace of every stage into DIR");
  auto* bench = app.add_subcommand(
      "bench", "time each stage of SCENE, median of several runs, tracing off and on");
  for (auto* c : {render, trace, bench}) {
    auto* scene_option = c->add_option("scene", scene_path, "scene file (.json)");
    // bench --scaling builds its own scenes, trace --batch reads a list
    if (c == render) scene_option->required();
    c->add_flag("--full-plan", full,
                "every stage does all its work on everything: nothing reduced by the planner");
  }
  std::string frames;
  for (auto* c : {render, trace}) {
    auto* out_option = c->add_option("-o,--out", out_dir, "output folder");
    if (c == render) out_option->required();  // trace --batch names a folder per scene
    c->add_option(
        "--frames", frames,
        "an animated scene's frames A:B (both included), or all: one image (render) or trace per frame");
  }
  trace->add_option("--stages", stages, "only these stages, e.g. cull,clip");
  trace->add_option("--polygons", polygons, "only these polygon ids, e.g. 3,7");
  trace->add_option("--window", window,
                    "only pixels x0 <= i < x1, y0 <= j < y1: x0,y0,x1,y1 (all: every pixel)");
  std::string batch;
  trace->add_option(
      "--batch", batch,
      "instead of SCENE -o DIR: trace every SCENE<TAB>OUTDIR line of this file, with the same options, in one process");
  trace->add_option(
      "--snapshot-every", every,
      "z-buffer snapshot every K polygons (0: only the final one; default: 1, or enough to keep to about " +
          std::to_string(kDefaultSnapshots) + " snapshots)");
  std::string html;
  trace->add_option("--html", html,
                    "also write the trace as one HTML file, the viewer inside, that opens from "
                    "disk (pipetrace export DIR FILE does the same for a folder)");
  bool pictures = true;
  trace->add_flag("--pictures,!--no-pictures", pictures,
                  "draw each traced stage's state as PNG pictures beside its JSON (default: on)");
  bench
      ->add_option(
          "--runs", runs,
          "runs per measurement, the median shown (default: " + std::to_string(kBenchRuns) +
              "; --scaling " + std::to_string(ScalingOptions{}.runs) + ", --accuracy " +
              std::to_string(AccuracyBenchOptions{}.runs) + ")")
      ->check(CLI::Range(1, 1000));
  int bench_threads = 0;
  bench
      ->add_option(
          "--threads", bench_threads,
          "threads the stages may use when timing a SCENE (default 1: the work's own cost, not "
          "the cost of sharing it out; --scaling times 1 thread and then every thread)")
      ->check(CLI::Range(1, 64));
  bool scaling = false;
  std::string sizes;
  bench->add_flag(
      "--scaling", scaling,
      "instead of SCENE: the speed benchmark, icospheres of 1k to 1M triangles, culling on and off");
  bool no_llvmpipe = false;
  bench->add_flag("--no-llvmpipe", no_llvmpipe,
                  "with --scaling: time pipetrace alone, without Mesa's llvmpipe beside each row");
  bench->add_option("--sizes", sizes,
                    "with --scaling: the square image sizes, e.g. 256,512,1024 (default 1024)");
  // The accuracy knobs (scene/knobs.h), each overriding the scene's own setting.
  std::map<std::string, std::string> knob;
  for (auto* c : {render, trace, bench}) {
    c->add_option("--shading", knob["shading"], "shading for every object, overriding the scene's")
        ->check(CLI::IsMember({"none", "flat", "gouraud", "phong"}));
    c->add_option("--interpolation", knob["interpolation"],
                  "affine (the lecture's) or perspective (E26), overriding the scene's")
        ->check(CLI::IsMember({"affine", "perspective"}));
    c->add_option("--arithmetic", knob["arithmetic"],
                  "rasterizer arithmetic, overriding the scene's")
        ->check(CLI::IsMember({"exact", "float", "double"}));
    c->add_option(
         "--samples", knob["samples"],
         "samples per pixel: 1, 4 or 16 (an ordered grid; each pixel their mean), overriding the scene's")
        ->check(CLI::IsMember({"1", "4", "16"}));
    c->add_option("--depth-format", knob["depth"], "z-buffer format, overriding the scene's")
        ->check(CLI::IsMember({"float32", "unorm16", "unorm24"}));
    c->add_option(
        "--tessellation", knob["tessellation"],
        "re-tessellate every curved surface at this level (sphere: frequency, 20 f^2 triangles; patches: f x f quads each)");
  }
  bool accuracy = false;
  int reference_rays = 4;
  bench->add_flag(
      "--accuracy", accuracy,
      "every accuracy knob one setting at a time: time and error against a ray-cast reference (needs -o DIR)");
  bench->add_option("-o,--out", out_dir,
                    "--accuracy: folder for accuracy.json, accuracy.svg and the images");
  bench
      ->add_option("--reference-rays", reference_rays,
                   "--accuracy: K x K reference rays per pixel (default 4)")
      ->check(CLI::Range(1, 16));
  auto* hard = app.add_subcommand(
      "hard-cases", "run the hard-case suite in every arithmetic and print which cases break");
  auto* explain = app.add_subcommand(
      "explain",
      "why a polygon is or is not drawn (--polygon), or what one pixel shows and why (--pixel; its shading needs a trace made with --window)");
  auto* diff = app.add_subcommand(
      "diff", "compare two traces of one scene stage by stage, with the grader's tolerances");
  std::string diff_a, diff_b, diff_pictures;
  bool diff_json = false;
  diff->add_option("A", diff_a, "the first trace folder (in the grader's reference's place)")
      ->required();
  diff->add_option("B", diff_b, "the second trace folder")->required();
  diff->add_option("-o,--out", diff_pictures,
                   "a folder for the difference pictures colour-diff.png and depth-diff.png");
  diff->add_flag("--json", diff_json, "print JSON instead of text");
  auto* export_command = app.add_subcommand(
      "export", "write a trace folder as one HTML file, the viewer inside, that opens from disk");
  std::string export_dir, export_file;
  int limit_mb = int(kExportLimitBytes >> 20);
  export_command->add_option("trace", export_dir, "trace folder (written by pipetrace trace -o)")
      ->required();
  export_command->add_option("file", export_file, "the HTML file to write, e.g. out/trace.html")
      ->required();
  export_command
      ->add_option("--limit-mb", limit_mb,
                   "the file's size limit in MB (default " + std::to_string(limit_mb) +
                       "): pictures that do not fit are left out, the z-buffer snapshots first")
      ->check(CLI::Range(1, 1024));
  auto* view = app.add_subcommand(
      "view",
      "serve the web viewer and a trace (or two, to compare) on 127.0.0.1, and print the address to open");
  std::string trace_dir, pixel;
  int port = 0;
  view->add_option("trace", trace_dir, "trace folder (written by pipetrace trace -o)")->required();
  std::string compare_dir;
  view->add_option(
      "compare", compare_dir,
      "a second trace folder of the same scene, to compare with the first side by side");
  view->add_option("--port", port, "port to listen on (0, the default: a free one)")
      ->check(CLI::Range(0, 65535));
  bool as_json = false;
  explain->add_option("trace", trace_dir, "trace folder (written by pipetrace trace -o)")
      ->required();
  int64_t polygon = -1;
  auto* pixel_option =
      explain->add_option("--pixel", pixel, "the pixel: I,J (column, row; row 0 at the top)");
  auto* polygon_option = explain->add_option(
      "--polygon", polygon, "the polygon id: its path, verdict by verdict, from cull to the image");
  polygon_option->check(CLI::NonNegativeNumber)->excludes(pixel_option);
  explain->add_flag("--json", as_json, "print JSON instead of text");

  // grade and gen (issue 5): their options are in src/grade/cli.cpp
  const auto grade_commands = grade::add_commands(app);
  CLI11_PARSE(app, argc, argv);
  if (auto code = grade::run_commands(*grade_commands)) return *code;
  if (hard->parsed()) return print_hard_cases();
  try {
    if (diff->parsed()) return diff_traces(diff_a, diff_b, diff_pictures, diff_json);
    if (export_command->parsed())
      return write_export(export_dir, export_file, std::int64_t(limit_mb) << 20);
    if (view->parsed())
      return serve_viewer(trace_dir, compare_dir, port, [](const std::string& url) {
        std::printf(
            "viewer: %s\n(serving the viewer and this trace on 127.0.0.1 only; Ctrl-C stops it)\n",
            url.c_str());
        std::fflush(stdout);
      });
    if (explain->parsed() && polygon_option->count())
      return explain_polygon(trace_dir, polygon, as_json);
    if (explain->parsed() && !pixel_option->count())
      throw InputError(
          "explain: give --polygon N (why polygon N is or is not drawn) or --pixel I,J");
    if (explain->parsed()) {
      const auto ij = split(pixel, ',');
      if (ij.size() != 2) throw InputError("--pixel: expected I,J, e.g. --pixel 12,7");
      return explain_pixel(trace_dir, int(parse_int(ij[0], "--pixel")),
                           int(parse_int(ij[1], "--pixel")), as_json);
    }
    // the scenes, built in code
    if (bench->parsed() && (scaling || !sizes.empty() || no_llvmpipe)) {
      if (!scaling)
        throw InputError(std::string("bench: ") + (sizes.empty() ? "--no-llvmpipe" : "--sizes") +
                         " goes with --scaling");
      if (!scene_path.empty())
        throw InputError("bench: give either a SCENE file or --scaling, not both");
      bool knobs = full || accuracy;
      for (const auto& [name, value] : knob) knobs |= !value.empty();
      if (knobs)
        throw InputError(
            "bench --scaling: its scenes are fixed (the issue's); --accuracy, --full-plan and knobs such as --shading go with a SCENE file");
      if (bench_threads)
        throw InputError(
            "bench --scaling: it times 1 thread and then every thread (PIPETRACE_THREADS sets how many); --threads goes with a SCENE file");
      ScalingOptions options = scaling_options(runs ? runs : ScalingOptions{}.runs, sizes);
      options.llvmpipe = !no_llvmpipe;
      return run_scaling_bench(options);
    }
    if (bench->parsed() && scene_path.empty())
      throw InputError("bench: give a SCENE file, or --scaling for the built-in sphere series");
    if (trace->parsed() && !html.empty() && (!batch.empty() || !frames.empty()))
      throw InputError(
          "trace --html: one file holds one trace; give no --batch or --frames (export one "
          "frame's folder with pipetrace export DIR/frame-NNNN FILE)");
    if (trace->parsed() && !batch.empty()) {
      if (!scene_path.empty() || !out_dir.empty() || !frames.empty())
        throw InputError(
            "trace --batch LIST: the scenes and folders are LIST's; give no SCENE, -o or --frames");
      return run_batch(batch, [&](const std::string& file, const std::string& dir) {
        Scene scene = load_scene(file);
        apply_knobs(scene, knob);
        const Plan plan = make_plan(scene, PlanOptions{full});
        trace_into(scene, plan,
                   make_filter(stages, polygons, window_for(window, scene),
                               every < 0 ? default_snapshot_every(scene.polygon_count()) : every),
                   dir, pictures);
      });
    }
    if (trace->parsed() && (scene_path.empty() || out_dir.empty()))
      throw InputError("trace: give SCENE and -o DIR (or --batch LIST)");
    Scene scene = load_scene(scene_path);
    apply_knobs(scene, knob);
    if (bench->parsed()) set_pipeline_threads(bench_threads ? bench_threads : 1);
    if (accuracy) {
      if (out_dir.empty()) throw InputError("bench --accuracy: give the output folder with -o DIR");
      prepare_output(out_dir);
      return run_accuracy_bench(
          scene, out_dir,
          AccuracyBenchOptions{runs ? runs : AccuracyBenchOptions{}.runs, reference_rays, full});
    }
    Plan plan = make_plan(scene, PlanOptions{full});
    if (bench->parsed()) return run_bench(scene, plan, runs ? runs : kBenchRuns);
    TraceFilter filter =
        make_filter(stages, polygons, window_for(window, scene),
                    every < 0 ? default_snapshot_every(scene.polygon_count()) : every);
    if (!frames.empty()) {
      const FrameRange range = parse_frames(frames, scene, render->parsed() ? 10000 : 1000);
      prepare_output(out_dir);
      if (render->parsed())
        render_frames(scene, PlanOptions{full}, range, out_dir);
      else
        trace_frames(scene, PlanOptions{full}, range, out_dir, filter, pictures);
      std::cout << (render->parsed()
                        ? "frames: " + out_dir + "/frame-NNNN.png, " + out_dir + "/animation.gif\n"
                        : "traces: " + out_dir + "/frame-NNNN/, listed in " + out_dir +
                              "/animation.json\n");
      return 0;
    }
    if (render->parsed()) {
      prepare_output(out_dir);
      Recorder off;
      RunResult r = run_pipeline(scene, plan, off);
      write_frame(r.output(), out_dir);
      std::cout << "image: " << out_dir << "/colour.png\ndepth: " << out_dir << "/depth.exr\n";
    } else {
      trace_into(scene, plan, filter, out_dir, pictures);
      std::cout << "image: " << out_dir << "/colour.png\ntrace: " << out_dir << "/trace.json\n";
      if (!html.empty()) return write_export(out_dir, html, kExportLimitBytes);
    }
    return 0;
  } catch (const InputError& e) {
    std::cerr << "pipetrace: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pipetrace: error: " << e.what() << "\n";
    return 3;
  }
}
