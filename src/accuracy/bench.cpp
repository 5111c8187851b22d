#include "accuracy/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "accuracy/metrics.h"
#include "accuracy/plot.h"
#include "accuracy/reference.h"
#include "frame/image_io.h"
#include "pipeline/pipeline.h"
#include "trace/recorder.h"
#include "scene/knobs.h"

namespace pt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Setting {
  std::string id, knob, value;
  bool baseline = false;
  size_t polygons = 0;
  std::array<double, kStageCount + 1> ms{};  // per stage, then the whole run (resolve included)
  AccuracyError error;
  bool pareto = false;
};

// The settings to try: the baseline, then each knob's other values. A knob the scene cannot
// take (tessellation without a curved surface) is left out, and the table says why.
std::vector<Setting> settings_for(const Scene& scene, std::vector<std::string>& skipped) {
  std::vector<Setting> out(1);
  out[0].id = out[0].knob = out[0].value = "baseline", out[0].baseline = true;
  for (const std::string& knob : knob_names()) {
    const std::string now = knob_value(scene, knob);
    if (knob == "tessellation" && now == "none") {
      skipped.push_back("tessellation: the scene has no curved surface (\"surface\")");
      continue;
    }
    for (const std::string& v : knob_values(knob))
      if (v != now) {
        Setting s;
        s.id = knob + "-" + v, s.knob = knob, s.value = v;
        out.push_back(s);
      }
  }
  return out;
}

// Renders the setting once to warm up, then `runs` times, untraced; keeps the medians and the last run.
RunResult time_setting(const Scene& scene, const Plan& plan, int runs, Setting& s) {
  std::array<std::vector<double>, kStageCount + 1> t;
  Recorder warm;
  RunResult last = run_pipeline(scene, plan, warm);  // untimed: first touches of memory are not the setting's cost
  for (int r = 0; r < runs; ++r) {
    Recorder off;
    const auto t0 = Clock::now();
    last = run_pipeline(scene, plan, off);
    const double total = seconds_since(t0);
    for (int k = 0; k < kStageCount; ++k) t[k].push_back(last.seconds[k]);
    t[kStageCount].push_back(total);
  }
  for (int k = 0; k <= kStageCount; ++k) s.ms[k] = median(t[k]) * 1e3;
  return last;
}

// Not beaten on both time and error: no other setting at most as slow and as wrong, and
// better in one of the two.
void mark_pareto(std::vector<Setting>& all) {
  for (Setting& a : all) {
    a.pareto = std::none_of(all.begin(), all.end(), [&](const Setting& b) {
      const double ta = a.ms[kStageCount], tb = b.ms[kStageCount], ea = a.error.rmse_mean, eb = b.error.rmse_mean;
      return &a != &b && tb <= ta && eb <= ea && (tb < ta || eb < ea);
    });
  }
}

void write_error_image(const std::string& path, const ReferenceImage& ref, const Rendered& img) {
  std::vector<float> e(img.rgb.size());
  for (size_t i = 0; i < e.size(); ++i)
    e[i] = std::min(1.0f, 4.0f * std::abs(std::clamp(img.rgb[i], 0.0f, 1.0f) - ref.rgb[i]));
  write_rgb_png(path, img.width, img.height, e);
}

ojson setting_json(const Setting& s) {
  ojson ms = {{"total", s.ms[kStageCount]}};
  for (int k = 0; k < kStageCount; ++k) ms[stage_name(Stage(k))] = s.ms[k];
  const AccuracyError& e = s.error;
  const auto& h = e.highlight;
  ojson err = {{"rmse", {e.rmse[0], e.rmse[1], e.rmse[2]}},
               {"rmse_mean", e.rmse_mean},
               {"max", {e.max_abs[0], e.max_abs[1], e.max_abs[2]}},
               {"max_mean", e.max_abs_mean},
               {"coverage_wrong", e.coverage_wrong},
               {"depth_order_wrong", e.depth_order_wrong},
               {"highlight", {{"reference", h.reference.value}, {"rendered", h.rendered.value}, {"difference", h.difference},
                              {"reference_at", {h.reference.x, h.reference.y}}, {"rendered_at", {h.rendered.x, h.rendered.y}}}}};
  return {{"id", s.id}, {"knob", s.knob}, {"value", s.value}, {"baseline", s.baseline}, {"polygons", s.polygons},
          {"time_ms", ms}, {"error", err}, {"pareto", s.pareto}, {"image", s.id + ".png"}, {"error_image", "error-" + s.id + ".png"}};
}

ojson metrics_json(int k) {
  return {{"rmse", "root mean square error per channel (r, g, b) over all pixels, colours clamped to [0, 1], against the reference"},
          {"max", "the largest absolute error per channel over all pixels"},
          {"coverage_wrong", "pixels whose covered fraction differs from the reference's (" + std::to_string(k * k) +
                                 " rays) by more than 1/2: on the wrong side of a silhouette"},
          {"depth_order_wrong", "pixels showing a surface that the reference's centre ray meets behind a nearer one (E19 got the order wrong)"},
          {"highlight", "the brightest pixel (mean of r, g, b) of the reference and of the rendering, and rendered - reference"}};
}

ojson baseline_json(const Scene& scene) {
  ojson b;
  for (const std::string& knob : knob_names()) b[knob] = knob_value(scene, knob);
  return b;
}

void print_table(const std::vector<Setting>& all) {
  std::printf("%-14s %-12s %9s %9s %8s %8s %7s %6s %9s %s\n", "knob", "value", "polygons", "ms", "rmse", "max", "cover", "order",
              "highlight", "pareto");
  for (const Setting& s : all)
    std::printf("%-14s %-12s %9zu %9.3f %8.5f %8.4f %7lld %6lld %+9.4f %s\n", s.knob.c_str(), s.value.c_str(), s.polygons, s.ms[kStageCount],
                s.error.rmse_mean, s.error.max_abs_mean, (long long)s.error.coverage_wrong, (long long)s.error.depth_order_wrong,
                s.error.highlight.difference, s.pareto ? "*" : "");
}

}  // namespace

int run_accuracy_bench(const Scene& base, const std::string& dir, const AccuracyBenchOptions& o) {
  std::printf("pipetrace bench --accuracy: %s, %d x %d, median of %d runs per setting\n", base.file.c_str(), base.image_width(),
              base.image_height(), o.runs);
  auto t0 = Clock::now();
  const ReferenceImage ref = ray_cast(base, o.reference_rays);
  const double ref_seconds = seconds_since(t0);
  write_rgb_png(dir + "/reference.png", ref.width, ref.height, ref.rgb);
  std::printf("reference: the smooth surfaces ray-cast, %d rays per pixel, E24 at the true normal: %.2f s\n",
              o.reference_rays * o.reference_rays, ref_seconds);

  std::vector<std::string> skipped;
  std::vector<Setting> all = settings_for(base, skipped);
  for (Setting& s : all) {
    Scene scene = base;
    if (!s.baseline) set_knob(scene, s.knob, s.value);
    s.polygons = scene.polygon_count();
    const Plan plan = make_plan(scene, PlanOptions{o.full_plan});
    const RunResult run = time_setting(scene, plan, o.runs, s);
    const Rendered img = rendered_from(scene, run, scene.sample_side());
    s.error = compare(ref, img, scene);
    write_rgb_png(dir + "/" + s.id + ".png", img.width, img.height, img.rgb);
    write_error_image(dir + "/error-" + s.id + ".png", ref, img);
  }
  mark_pareto(all);
  print_table(all);
  for (const std::string& why : skipped) std::printf("left out: %s\n", why.c_str());

  ojson list = ojson::array();
  for (const Setting& s : all) list.push_back(setting_json(s));
  ojson j = {{"pipetrace_accuracy", 1},
             {"scene_file", std::filesystem::path(base.file).filename().string()},
             {"image", {{"width", base.image_width()}, {"height", base.image_height()}}},
             {"runs", o.runs},
             {"reference", {{"method", "ray cast of the smooth surfaces (spheres exactly, Bezier patches by Newton's method, polygons as planes), E24 at the true normal"},
                            {"rays_per_pixel", o.reference_rays * o.reference_rays},
                            {"seconds", ref_seconds},
                            {"image", "reference.png"}}},
             {"baseline", baseline_json(base)},
             {"left_out", skipped},
             {"metrics", metrics_json(o.reference_rays)},
             {"settings", list}};
  write_json(dir + "/accuracy.json", j, true);
  write_accuracy_svg(dir + "/accuracy.svg", j);
  std::printf("table: %s/accuracy.json, plot: %s/accuracy.svg (pipetrace view %s shows both)\n", dir.c_str(), dir.c_str(), dir.c_str());
  return 0;
}

}  // namespace pt
