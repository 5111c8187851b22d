#include "grade/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <stdexcept>

#include "base/boundaries.h"
#include "grade/comparer.h"
#include "grade/diagnose.h"
#include "grade/json_diff.h"
#include "grade/tolerances.h"

namespace pt::grade {
namespace {

// ---- The checks, the tolerances ----

const std::vector<CheckInfo> kChecks = {
    {"cull.normal", Stage::Cull,
     "E9: P0, Newell's normal Np, V = E - P0 and Np . V of every polygon"},
    {"cull.verdict", Stage::Cull,
     "E9: the verdict (visible iff Np . V > 0) and the polygons passed on to clip"},
    {"clip.project", Stage::Clip,
     "E10, E11: every corner's clip coordinates and its six boundary values"},
    {"clip.trivial", Stage::Clip, "E12: trivial accept and trivial reject (and the planes named)"},
    {"clip.crossings", Stage::Clip,
     "E13: each crossing edge, plane by plane: b0, b1, t and the new vertex"},
    {"clip.attributes", Stage::Clip,
     "E13: the new vertices' attributes, interpolated with the same t"},
    {"clip.output", Stage::Clip,
     "E13: the polygon after each plane, the verdict, and the polygons passed on to screen"},
    {"screen.divide", Stage::Screen,
     "E14: normalised device coordinates (xs, ys, zs) and 1/w of every corner"},
    {"screen.viewport", Stage::Screen,
     "E15: pixel coordinates, and the corners as the rasterizer snapped them"},
    {"screen.attributes", Stage::Screen,
     "the corners' attributes, carried through the divide unchanged"},
    {"raster.coverage", Stage::Raster,
     "E16, E17: the pixels of every span (first .. last) and the fragments the depth stage received"},
    {"raster.edges", Stage::Raster, "E16: xstart and xend of every span"},
    {"raster.depth", Stage::Raster, "E18: the depth at both ends of every span"},
    {"raster.attributes", Stage::Raster, "E20 (E26): the attributes at both ends of every span"},
    {"depth.z", Stage::Depth, "E18: the depth of every fragment"},
    {"depth.test", Stage::Depth,
     "E19: the z-buffer before every fragment, and whether it was kept"},
    {"depth.buffer", Stage::Depth,
     "E19: fragments, kept and rejected per polygon, the fragment each pixel shows, the final z-buffer (depth.exr)"},
    {"shade.terms", Stage::Shade,
     "E24, E25: each polygon's shading and flat shading's terms at its centroid; E24 at each pixel (Phong)"},
    {"shade.values", Stage::Shade, "E21, E22 (E26): the values interpolated at every pixel"},
    {"shade.colour", Stage::Shade,
     "E24: the colour of every fragment, and the final image (colour.png)"},
};

}  // namespace

std::string stage_file(Stage s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d-%s.json", int(s) + 1, stage_name(s));
  return buf;
}

const std::vector<CheckInfo>& all_checks() { return kChecks; }

const CheckInfo* find_check(const std::string& id) {
  for (const CheckInfo& c : kChecks)
    if (id == c.id) return &c;
  return nullptr;
}

const std::vector<NamedTolerance>& tolerances() { return kTolerances; }

std::vector<NamedTolerance> tolerances_in_force(const ToleranceOverrides& overrides) {
  std::vector<NamedTolerance> t = kTolerances;
  for (NamedTolerance& n : t)
    if (auto it = overrides.find(n.key); it != overrides.end()) n.tol = it->second;
  return t;
}

const char* to_string(Status s) {
  switch (s) {
    case Status::Pass: return "pass";
    case Status::Fail: return "FAIL";
    case Status::Skipped: return "skipped";
  }
  return "?";
}

static SceneResult blank(const std::string& name) {
  SceneResult r;
  r.name = name;
  for (const CheckInfo& c : kChecks) r.checks.push_back({c.id, Status::Skipped, "", 0, 0});
  return r;
}

// A check owes what the reference's own trace holds for it (`owed`, from the reference compared
// with itself): nothing owed, skipped; owed but nothing compared, failed with the reason.
static void settle(SceneResult& r, const SceneResult* owed) {
  for (size_t k = 0; k < r.checks.size(); ++k) {
    CheckResult& c = r.checks[k];
    if (owed) c.exercised = owed->checks[k].compared + owed->checks[k].failed;
    if (c.failed)
      c.status = Status::Fail;
    else if (owed ? c.exercised == 0 : c.compared == 0)
      c.status = Status::Skipped;
    else if (c.compared)
      c.status = Status::Pass;
    else {
      c.status = Status::Fail, c.failed = 1;
      if (c.message.empty())
        c.message = "not compared: each of the reference's " + std::to_string(c.exercised) +
                    " items for it diverged in an earlier stage (first: " + r.first + ")";
      if (r.first.empty()) r.first = c.message;
    }
    if (c.status == Status::Skipped)
      c.message = owed && !owed->checks[k].message.empty() ? owed->checks[k].message
                                                           : "nothing of this kind in the scene";
  }
}

std::string view_address(const std::string& message) {
  // The opening is the grader's own words, up to the second ": "; the values after it may be the
  // submission's and are not read.
  const size_t colon = message.find(": ");
  if (colon == std::string::npos || !stage_from_name(message.substr(0, colon))) return "";
  const size_t end = message.find(": ", colon + 2);
  const std::string at =
      message.substr(colon + 2, end == std::string::npos ? end : end - colon - 2);
  std::string view = "#stage=" + message.substr(0, colon);
  static const std::regex polygon(R"(polygon (\d{1,9}))"), scanline(R"(scanline (\d{1,9}))"),
      pixel(R"(pixel \((\d{1,5}), (\d{1,5})\))");
  std::smatch m;
  if (std::regex_search(at, m, polygon)) view += "&polygon=" + m[1].str();
  if (std::regex_search(at, m, scanline)) view += "&scanline=" + m[1].str();
  if (std::regex_search(at, m, pixel)) view += "&pixel=" + m[1].str() + "," + m[2].str();
  return view;
}

SceneResult failed_scene(const std::string& name, const std::string& error,
                         const std::string& output) {
  SceneResult r = blank(name);
  r.error = error, r.output = output, r.first = error;
  for (CheckResult& c : r.checks) c.failed = 1, c.message = error;
  settle(r, nullptr);
  return r;
}

void hide_details(SceneResult& r) {
  static const std::string hidden = " (a hidden scene: its details are not shown)";
  const bool failed_outright = !r.error.empty();
  r.output.clear(), r.notes.clear();
  r.first.clear(), r.first_view.clear();
  for (CheckResult& c : r.checks) {
    if (c.status != Status::Fail) continue;
    const CheckInfo* info = find_check(c.id);
    if (failed_outright)
      c.message = r.error;
    else
      c.message = std::string(stage_name(info->stage)) + ": " + c.id +
                  (c.message.rfind("not compared", 0) == 0 ? " not compared" : " diverges") +
                  hidden;
    if (r.first.empty()) r.first = c.message;
  }
}

SceneResult compare_traces(const TraceFolder& reference, const TraceFolder& submission,
                           const std::string& name, const std::string& scratch,
                           const ToleranceOverrides& overrides) {
  const InForce guard(overrides);
  SceneResult owed = blank(name);
  Comparer(reference, reference, owed, scratch).run();
  SceneResult r = blank(name);
  Comparer(reference, submission, r, scratch).run();
  settle(r, &owed);
  r.first_view = view_address(r.first);
  return r;
}

}  // namespace pt::grade
