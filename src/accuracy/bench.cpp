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
#include "base/parallel.h"
#include "bench/timing.h"
#include "frame/image_io.h"
#include "run/pipeline.h"
#include "scene/knobs.h"

namespace pt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Setting {
  std::string id, knob, value;
  bool baseline = false;
  Scene scene;
  Plan plan;
  Timing timing;
  RunResult run;  // the last timed run's outputs: its image is the one measured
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
  for (Setting& s : out) {
    s.scene = scene;
    if (!s.baseline) set_knob(s.scene, s.knob, s.value);
  }
  return out;
}

// Every setting by bench/timing.h's one method, and the baseline once more after the last, so
// that the two baseline figures show the noise floor: a setting whose spread overlaps the
// baseline's costs the same, whatever its median says. Returns the baseline's second timing.
Timing time_settings(std::vector<Setting>& all, const TimingMethod& method) {
  std::vector<Contender> c(all.size() + 1);
  for (size_t i = 0; i <= all.size(); ++i) {
    const Setting& s = all[i < all.size() ? i : 0];
    c[i].scene = &s.scene, c[i].plan = &s.plan;
  }
  time_interleaved(c, method);
  for (size_t i = 0; i < all.size(); ++i)
    all[i].timing = c[i].timing, all[i].run = std::move(c[i].result);
  return c.back().timing;
}

// Not beaten on both time and error (bench/spread.h's pareto_front), on the milliseconds
// accuracy.json holds, so that a reader of the file re-derives the very same flags.
void mark_pareto(std::vector<Setting>& all) {
  std::vector<Spread> ms;
  std::vector<double> error;
  for (const Setting& s : all) {
    ms.push_back(scaled(s.timing.total, 1e3));
    error.push_back(s.error.rmse_mean);
  }
  const std::vector<bool> front = pareto_front(ms, error);
  for (size_t i = 0; i < all.size(); ++i) all[i].pareto = front[i];
}

void write_error_image(const std::string& path, const ReferenceImage& ref, const Rendered& img) {
  std::vector<float> e(img.rgb.size());
  for (size_t i = 0; i < e.size(); ++i)
    e[i] = std::min(1.0f, 4.0f * std::abs(std::clamp(img.rgb[i], 0.0f, 1.0f) - ref.rgb[i]));
  write_rgb_png(path, img.width, img.height, e);
}

// Milliseconds per stage and for the whole run: the medians, and beside them their spreads.
ojson time_json(const Timing& t) {
  ojson ms, range;
  auto put = [&](const char* name, const Spread& s) {
    const Spread m = scaled(s, 1e3);
    ms[name] = m.median, range[name] = {m.low, m.high};
  };
  put("total", t.total);
  for (int k = 0; k < kStageCount; ++k) put(stage_name(Stage(k)), t.stage[k]);
  return {{"time_ms", ms}, {"time_range_ms", range}};
}

ojson setting_json(const Setting& s) {
  const ojson times = time_json(s.timing);
  const AccuracyError& e = s.error;
  const auto& h = e.highlight;
  ojson err = {{"rmse", {e.rmse[0], e.rmse[1], e.rmse[2]}},
               {"rmse_mean", e.rmse_mean},
               {"max", {e.max_abs[0], e.max_abs[1], e.max_abs[2]}},
               {"max_mean", e.max_abs_mean},
               {"coverage_wrong", e.coverage_wrong},
               {"depth_order_wrong", e.depth_order_wrong},
               {"highlight",
                {{"reference", h.reference.value},
                 {"rendered", h.rendered.value},
                 {"difference", h.difference},
                 {"reference_at", {h.reference.x, h.reference.y}},
                 {"rendered_at", {h.rendered.x, h.rendered.y}}}}};
  return {{"id", s.id},
          {"knob", s.knob},
          {"value", s.value},
          {"baseline", s.baseline},
          {"polygons", s.scene.polygon_count()},
          {"time_ms", times["time_ms"]},
          {"time_range_ms", times["time_range_ms"]},
          {"error", err},
          {"pareto", s.pareto},
          {"image", s.id + ".png"},
          {"error_image", "error-" + s.id + ".png"}};
}

ojson metrics_json(int k) {
  return {
      {"rmse",
       "root mean square error per channel (r, g, b) over all pixels, colours clamped to [0, 1], against the reference"},
      {"max", "the largest absolute error per channel over all pixels"},
      {"coverage_wrong", "pixels whose covered fraction differs from the reference's (" +
                             std::to_string(k * k) +
                             " rays) by more than 1/2: on the wrong side of a silhouette"},
      {"depth_order_wrong",
       "pixels showing a surface that the reference's centre ray meets behind a nearer one (E19 got the order wrong)"},
      {"highlight",
       "the brightest pixel (mean of r, g, b) of the reference and of the rendering, and rendered - reference"}};
}

ojson baseline_json(const Scene& scene) {
  ojson b;
  for (const std::string& knob : knob_names()) b[knob] = knob_value(scene, knob);
  return b;
}

// "shading gouraud, interpolation perspective, ...": what the baseline row is.
std::string baseline_words(const Scene& scene) {
  std::string out;
  for (const std::string& knob : knob_names())
    out += (out.empty() ? "" : ", ") + knob + " " + knob_value(scene, knob);
  return out;
}

void print_row(const char* knob, const char* value, size_t polygons, const Timing& t,
               const AccuracyError* e, bool pareto) {
  std::printf("%-14s %-12s %9zu %9.3f %17s", knob, value, polygons, t.total.median * 1e3,
              range_text(t.total, 1e3).c_str());
  if (e)
    std::printf(" %8.5f %8.4f %7lld %6lld %+9.4f %s", e->rmse_mean, e->max_abs_mean,
                (long long)e->coverage_wrong, (long long)e->depth_order_wrong,
                e->highlight.difference, pareto ? "*" : "");
  std::printf("\n");
}

void print_table(const std::vector<Setting>& all, const Timing& baseline_end) {
  std::printf("baseline: %s; every other row changes one knob from it\n",
              baseline_words(all[0].scene).c_str());
  std::printf("%-14s %-12s %9s %9s %17s %8s %8s %7s %6s %9s %s\n", "knob", "value", "polygons",
              "ms", "(spread)", "rmse", "max", "cover", "order", "highlight", "pareto");
  for (const Setting& s : all)
    print_row(s.knob.c_str(), s.baseline ? "timed first" : s.value.c_str(), s.scene.polygon_count(),
              s.timing, &s.error, s.pareto);
  print_row("baseline", "timed last", all[0].scene.polygon_count(), baseline_end, nullptr, false);
  std::printf(
      "The baseline timed first and last shows the noise floor. pareto *: no other setting is as fast and as\n"
      "right and better in one; a time counts as faster only when its whole spread lies below the other's.\n");
}

}  // namespace

int run_accuracy_bench(const Scene& base, const std::string& dir, const AccuracyBenchOptions& o) {
  const TimingMethod method{o.runs, 1};
  std::printf("pipetrace bench --accuracy: %s, %d x %d\ntiming: %s\n", base.file.c_str(),
              base.image_width(), base.image_height(),
              describe(method, pipeline_threads()).c_str());
  auto t0 = Clock::now();
  const ReferenceImage ref = ray_cast(base, o.reference_rays);
  const double ref_seconds = seconds_since(t0);
  write_rgb_png(dir + "/reference.png", ref.width, ref.height, ref.rgb);
  std::printf(
      "reference: the smooth surfaces ray-cast, %d rays per pixel, E24 at the true normal: %.2f s\n",
      o.reference_rays * o.reference_rays, ref_seconds);

  std::vector<std::string> skipped;
  std::vector<Setting> all = settings_for(base, skipped);
  for (Setting& s : all) s.plan = make_plan(s.scene, PlanOptions{o.full_plan});
  const Timing baseline_end = time_settings(all, method);
  for (Setting& s : all) {
    const Rendered img = rendered_from(s.scene, s.run, s.scene.sample_side());
    s.error = compare(ref, img, s.scene);
    write_rgb_png(dir + "/" + s.id + ".png", img.width, img.height, img.rgb);
    write_error_image(dir + "/error-" + s.id + ".png", ref, img);
  }
  mark_pareto(all);
  print_table(all, baseline_end);
  for (const std::string& why : skipped) std::printf("left out: %s\n", why.c_str());

  ojson list = ojson::array();
  for (const Setting& s : all) list.push_back(setting_json(s));
  ojson j = {
      {"pipetrace_accuracy", 2},
      {"scene_file", std::filesystem::path(base.file).filename().string()},
      {"image", {{"width", base.image_width()}, {"height", base.image_height()}}},
      {"runs", o.runs},
      {"timing",
       {{"method", describe(method, pipeline_threads())},
        {"runs", method.runs},
        {"warmups", method.warmups},
        {"threads", pipeline_threads()},
        {"buffers", "reused from run to run"},
        {"order",
         "interleaved round by round: the baseline first, then every setting, then the baseline again"}}},
      {"baseline_timed_last", time_json(baseline_end)},
      {"reference",
       {{"method",
         "ray cast of the smooth surfaces (spheres exactly, Bezier patches by Newton's method, polygons as planes), E24 at the true normal"},
        {"rays_per_pixel", o.reference_rays * o.reference_rays},
        {"seconds", ref_seconds},
        {"image", "reference.png"}}},
      {"baseline", baseline_json(base)},
      {"left_out", skipped},
      {"metrics", metrics_json(o.reference_rays)},
      {"settings", list}};
  write_json(dir + "/accuracy.json", j, true);
  write_accuracy_svg(dir + "/accuracy.svg", j);
  std::printf("table: %s/accuracy.json, plot: %s/accuracy.svg (pipetrace view %s shows both)\n",
              dir.c_str(), dir.c_str(), dir.c_str());
  return 0;
}

}  // namespace pt
