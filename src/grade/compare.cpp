#include "grade/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "base/boundaries.h"
#include "grade/diagnose.h"
#include "grade/json_diff.h"
#include "grade/tolerances.h"

namespace pt::grade {
namespace {

// ---- The checks, the tolerances ----

const std::vector<CheckInfo> kChecks = {
    {"cull.normal", Stage::Cull, "E9: P0, Newell's normal Np, V = E - P0 and Np . V of every polygon"},
    {"cull.verdict", Stage::Cull, "E9: the verdict (visible iff Np . V > 0) and the polygons passed on to clip"},
    {"clip.project", Stage::Clip, "E10, E11: every corner's clip coordinates and its six boundary values"},
    {"clip.trivial", Stage::Clip, "E12: trivial accept and trivial reject (and the planes named)"},
    {"clip.crossings", Stage::Clip, "E13: each crossing edge, plane by plane: b0, b1, t and the new vertex"},
    {"clip.attributes", Stage::Clip, "E13: the new vertices' attributes, interpolated with the same t"},
    {"clip.output", Stage::Clip, "E13: the polygon after each plane, the verdict, and the polygons passed on to screen"},
    {"screen.divide", Stage::Screen, "E14: normalised device coordinates (xs, ys, zs) and 1/w of every corner"},
    {"screen.viewport", Stage::Screen, "E15: pixel coordinates, and the corners as the rasterizer snapped them"},
    {"screen.attributes", Stage::Screen, "the corners' attributes, carried through the divide unchanged"},
    {"raster.coverage", Stage::Raster, "E16, E17: the pixels of every span (first .. last) and the fragments the depth stage received"},
    {"raster.edges", Stage::Raster, "E16: xstart and xend of every span"},
    {"raster.depth", Stage::Raster, "E18: the depth at both ends of every span"},
    {"raster.attributes", Stage::Raster, "E20 (E26): the attributes at both ends of every span"},
    {"depth.z", Stage::Depth, "E18: the depth of every fragment"},
    {"depth.test", Stage::Depth, "E19: the z-buffer before every fragment, and whether it was kept"},
    {"depth.buffer", Stage::Depth, "E19: fragments, kept and rejected per polygon, the fragment each pixel shows, the final z-buffer (depth.exr)"},
    {"shade.terms", Stage::Shade, "E24, E25: each polygon's shading and flat shading's terms at its centroid; E24 at each pixel (Phong)"},
    {"shade.values", Stage::Shade, "E21, E22 (E26): the values interpolated at every pixel"},
    {"shade.colour", Stage::Shade, "E24: the colour of every fragment, and the final image (colour.png)"},
};

std::string stage_file(Stage s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d-%s.json", int(s) + 1, stage_name(s));
  return buf;
}

// ---- The comparison of one scene ----

class Comparer {
 public:
  Comparer(const TraceFolder& ref, const TraceFolder& sub, SceneResult& res, std::string scratch)
      : ref_(ref), sub_(sub), res_(res), scratch_(std::move(scratch)) {}

  void run() {
    if (!manifests()) return;
    cull();
    clip();
    screen();
    mark_pixels_of_bad_polygons();
    raster();
    mark_pixels_of_bad_polygons();
    depth();
    shade();
  }

 private:
  const TraceFolder &ref_, &sub_;
  SceneResult& res_;
  std::string scratch_;
  const Json *rman_ = nullptr, *sman_ = nullptr;
  int W_ = 0, H_ = 0;
  bool complete_ = true;  // every span of the trace is in it (no window, or a window over the whole image)
  std::string broken_;    // why a stage file of the submission could not be read: nothing later is compared
  std::set<int64_t> bad_;  // polygons left out of every later comparison
  std::vector<uint8_t> bad_px_;

  CheckResult& check(const char* id) {
    for (CheckResult& c : res_.checks)
      if (c.id == id) return c;
    throw std::logic_error(std::string("no check ") + id);
  }
  void fail(const char* id, const std::string& message) {
    CheckResult& c = check(id);
    if (c.failed++ == 0) c.message = message;
    if (res_.first.empty()) res_.first = message;
  }
  void ok(const char* id, size_t n = 1) { check(id).compared += n; }
  // The later parts of a stage that a polygon (or fragment) never reached, because an earlier
  // part diverged there: they fail too, since their inputs did not agree.
  void unreached(std::initializer_list<const char*> ids, const std::string& at) {
    for (const char* id : ids) {
      CheckResult& c = check(id);
      if (c.failed++ == 0) c.message = at + ": not compared, since an earlier part of this stage already diverged there";
    }
  }
  bool bad(int64_t p) const { return bad_.count(p) > 0; }
  bool bad_px(int i, int j) const { return bad_px_[size_t(j) * W_ + i] != 0; }
  void set_bad_px(int i, int j) { bad_px_[size_t(j) * W_ + i] = 1; }

  // What a diagnosis (diagnose.h) reads at a divergence: the field, both values, their records.
  static Divergence divergence(const char* check, const Diff& d, const Json* r, const Json* s) {
    Divergence v;
    v.check = check, v.path = d.path, v.expected = d.expected, v.got = d.got, v.ref = r, v.sub = s;
    return v;
  }

  void all_checks_of(Stage s, const std::function<void(CheckResult&)>& f) {
    for (CheckResult& c : res_.checks)
      if (find_check(c.id)->stage == s) f(c);
  }

  const Json* ref_file(const std::string& name) {
    std::string err;
    const Json* j = ref_.json(name, err);
    if (!j) throw std::runtime_error("the reference trace: " + err);
    return j;
  }

  static bool traced(const Json* manifest, Stage s) {
    for (const Json& e : array_or_empty(field(manifest, "stages")))
      if (as_str(field(&e, "stage")) == stage_name(s)) {
        const Json* t = field(&e, "traced");  // a stage the plan reduced has its records too
        return t && t->is_boolean() && t->get<bool>();
      }
    return false;
  }

  // The records of stage s from both traces, or false with the stage's checks settled.
  bool load(Stage s, const Json*& r, const Json*& sb) {
    if (!broken_.empty()) {
      all_checks_of(s, [&](CheckResult& c) { c.message = "not compared: " + broken_; });
      return false;
    }
    if (!traced(rman_, s)) {
      all_checks_of(s, [&](CheckResult& c) { c.message = std::string("not compared: the reference trace does not trace the ") + stage_name(s) + " stage"; });
      return false;
    }
    const std::string name = stage_file(s);
    r = field(ref_file(name), "records");
    if (!r || !r->is_array()) throw std::runtime_error("the reference trace: " + name + " has no records");
    std::string why;
    if (!traced(sman_, s)) why = "the submission's trace does not include the " + std::string(stage_name(s)) + " stage (trace.json)";
    const Json* file = why.empty() ? sub_.json(name, why) : nullptr;
    if (why.empty()) {
      sb = field(file, "records");
      if (!sb || !sb->is_array()) why = sub_.where(name) + " has no \"records\" list";
      else if (as_str(field(file, "stage")) != stage_name(s)) why = sub_.where(name) + " is not the " + std::string(stage_name(s)) + " stage's file";
    }
    if (!why.empty()) {
      all_checks_of(s, [&](CheckResult& c) { fail(c.id.c_str(), std::string(stage_name(s)) + ": " + why); });
      broken_ = why;
      return false;
    }
    return true;
  }
  // Another stage's records, for the evidence of what a stage passed on; nullptr if unreadable.
  const Json* records(const TraceFolder& f, const Json* manifest, Stage s) {
    if (!traced(manifest, s)) return nullptr;
    std::string err;
    const Json* r = field(f.json(stage_file(s), err), "records");
    return r && r->is_array() ? r : nullptr;
  }
  const Json* header(const TraceFolder& f, Stage s, const char* key) {
    std::string err;
    return field(f.json(stage_file(s), err), key);
  }

  // ---- trace.json ----

  bool manifests() {
    rman_ = ref_file("trace.json");
    std::string why = sub_.check();
    if (why.empty()) {
      sman_ = sub_.json("trace.json", why);
      if (sman_ && as_int(field(sman_, "pipetrace_trace")) != 1) why = sub_.where("trace.json") + " is not a pipetrace trace (version 1)";
    }
    const Json* img = field(rman_, "image");
    auto w = as_int(field(img, "width")), h = as_int(field(img, "height"));
    if (!w || !h || *w < 1 || *h < 1 || *w > 65536 || *h > 65536) throw std::runtime_error("the reference trace.json has no image size");
    W_ = int(*w), H_ = int(*h);
    bad_px_.assign(size_t(W_) * H_, 0);
    if (why.empty())
      for (const char* key : {"scene", "image", "trace_filter", "overrides", "conventions"}) {
        const Json* a = field(rman_, key);
        const Json* b = field(sman_, key);
        if (a && (!b || *a != *b)) {
          why = sub_.where("trace.json") + ": its \"" + key + "\" differs from the reference's: the traces are not of the same scene with the same options";
          break;
        }
      }
    if (why.empty()) {
      const Json* a = field(field(rman_, "plan"), "full");
      const Json* b = field(field(sman_, "plan"), "full");
      if (!a || !b || *a != *b) why = sub_.where("trace.json") + " was made with a different --full-plan setting than the reference";
    }
    if (!why.empty()) {
      res_.error = why;
      for (CheckResult& c : res_.checks) fail(c.id.c_str(), why);
      return false;
    }
    const Json* window = field(field(rman_, "trace_filter"), "window");
    if (window && window->is_array()) {
      auto v = [&](int k) { return window->size() == 4 ? as_int(&(*window)[k]).value_or(-1) : -1; };
      complete_ = v(0) <= 0 && v(1) <= 0 && v(2) >= W_ && v(3) >= H_;
    }
    if (const Json* polys = field(field(rman_, "trace_filter"), "polygons"); polys && polys->is_array()) complete_ = false;
    return true;
  }

  // ---- cull: E9 ----

  void cull() {
    const Json *R, *S;
    if (!load(Stage::Cull, R, S)) return;
    const Index sub = by_polygon(*S);
    const Json* rclip = records(ref_, rman_, Stage::Clip);
    const Json* sclip = records(sub_, sman_, Stage::Clip);
    const Index rpassed = rclip ? by_polygon(*rclip) : Index{}, spassed = sclip ? by_polygon(*sclip) : Index{};
    const auto [agreeing, inverted] = inverted_verdicts(*R, sub);
    for (const Json& r : *R) {
      const auto p = as_int(field(&r, "polygon"));
      if (!p) continue;
      const std::string at = "cull: polygon " + std::to_string(*p);
      auto it = sub.find(*p);
      if (it == sub.end()) {
        fail("cull.verdict", at + ": no record in 03-cull.json");
        bad_.insert(*p);
        continue;
      }
      const Json& s = *it->second;
      bool good = true;
      Diff d;
      if (differ_in(r, s, {"P0", "Np", "V", "Np_dot_V", "orientation"}, geom_tol, d))
        fail("cull.normal", with_diagnosis(at + ": " + d.text(), divergence("cull.normal", d, &r, &s))), good = false;
      else ok("cull.normal");
      const std::string rv = as_str(field(&r, "verdict")), sv = as_str(field(&s, "verdict"));
      if (rv != sv) {
        if (edge_on(r)) {
          res_.notes.push_back(at + " is edge-on (Np . V = " + num(field(&r, "Np_dot_V")->get<double>()) +
                               "): either verdict is accepted, and it is left out of later stages");
          ok("cull.verdict");
          bad_.insert(*p);
          continue;
        }
        const double nv = field(&r, "Np_dot_V") && field(&r, "Np_dot_V")->is_number() ? field(&r, "Np_dot_V")->get<double>() : 0;
        Divergence v = divergence("cull.verdict", {"verdict", field(&r, "verdict"), field(&s, "verdict")}, &r, &s);
        v.polygons = agreeing, v.inverted = inverted;
        fail("cull.verdict", with_diagnosis(at + ": expected verdict " + rv + " (Np . V = " + num(nv) + (nv > 0 ? " > 0" : " <= 0") + "), got " + (sv.empty() ? "none" : sv), v));
        good = false;
      } else if (rclip && sclip && (rpassed.count(*p) != 0) != (spassed.count(*p) != 0)) {
        fail("cull.verdict", at + ": the verdict is " + rv + ", yet the polygon " + (spassed.count(*p) ? "was" : "was not") +
                                 " passed on to clip (04-clip.json)");
        good = false;
      } else {
        ok("cull.verdict");
      }
      if (!good) bad_.insert(*p);
    }
  }
  // For cull.verdict's diagnosis: the polygons whose Np . V agrees (and is not edge-on), and how
  // many of them got the opposite verdict.
  static std::pair<size_t, size_t> inverted_verdicts(const Json& R, const Index& sub) {
    size_t n = 0, inverted = 0;
    for (const Json& r : R) {
      const auto p = as_int(field(&r, "polygon"));
      const auto it = p ? sub.find(*p) : sub.end();
      Diff d;
      if (it == sub.end() || edge_on(r) || differ_in(r, *it->second, {"Np_dot_V"}, geom_tol, d)) continue;
      const std::string rv = as_str(field(&r, "verdict")), sv = as_str(field(it->second, "verdict"));
      if ((rv != "visible" && rv != "culled") || (sv != "visible" && sv != "culled")) continue;
      ++n, inverted += rv != sv;
    }
    return {n, inverted};
  }
  static bool edge_on(const Json& r) {
    const Json *np = field(&r, "Np"), *v = field(&r, "V"), *d = field(&r, "Np_dot_V");
    if (!np || !v || !d || !d->is_number() || !numeric_array(*np) || !numeric_array(*v)) return false;
    double ln = 0, lv = 0;
    for (const Json& x : *np) ln += x.get<double>() * x.get<double>();
    for (const Json& x : *v) lv += x.get<double>() * x.get<double>();
    return std::fabs(d->get<double>()) <= 1e-9 * std::sqrt(ln * lv);
  }

  // ---- clip: E10-E13 ----

  void clip() {
    const Json *R, *S;
    if (!load(Stage::Clip, R, S)) return;
    const Index sub = by_polygon(*S);
    const Json* rs = records(ref_, rman_, Stage::Screen);
    const Json* ss = records(sub_, sman_, Stage::Screen);
    const Index rscreen = rs ? by_polygon(*rs) : Index{}, sscreen = ss ? by_polygon(*ss) : Index{};
    for (const Json& r : *R) {
      const auto p = as_int(field(&r, "polygon"));
      if (!p || bad(*p)) continue;
      const std::string at = "clip: polygon " + std::to_string(*p);
      auto it = sub.find(*p);
      if (it == sub.end()) {
        fail("clip.output", at + ": no record in 04-clip.json");
        bad_.insert(*p);
        continue;
      }
      const bool good = clip_polygon(r, *it->second, at) && clip_passed_on(r, *p, at, rs && ss, rscreen, sscreen);
      if (!good) bad_.insert(*p);
    }
    // A polygon the submission passed on that the reference clipped away or never had.
    for (const auto& [p, rec] : sscreen)
      if (!bad(p) && rs && !rscreen.count(p)) {
        fail("clip.output", "clip: polygon " + std::to_string(p) + ": passed on to screen, but the reference has no such polygon after clipping");
        bad_.insert(p);
      }
  }

  bool clip_polygon(const Json& r, const Json& s, const std::string& at) {
    Diff d;
    if (differ_in(r, s, {"vertices", "eye", "clip", "boundaries"}, geom_tol, d)) {
      const char* what = d.path.rfind("clip", 0) == 0 ? " (clip coordinates, E10)" : d.path.rfind("boundaries", 0) == 0 ? " (boundary values, E11)" : "";
      fail("clip.project", with_diagnosis(at + ": " + d.text() + what, divergence("clip.project", d, &r, &s)));
      const std::string v = as_str(field(&r, "verdict"));
      if (v == "accept" || v == "reject") unreached({"clip.trivial"}, at);
      if (has_crossings(r, "t")) unreached({"clip.crossings"}, at);
      if (has_crossings(r, "attributes")) unreached({"clip.attributes"}, at);
      if (v != "reject") unreached({"clip.output"}, at);
      return false;
    }
    ok("clip.project");
    const std::string rv = as_str(field(&r, "verdict")), sv = as_str(field(&s, "verdict"));
    auto trivial = [](const std::string& v) { return v == "accept" || v == "reject"; };
    if (trivial(rv) || trivial(sv)) {
      if (rv != sv) {
        std::string why = rv == "reject" ? " (every corner is outside " + show(field(&r, "outside") ? *field(&r, "outside") : Json(), 6) + ")"
                          : rv == "accept" ? " (every corner is inside every plane)" : "";
        fail("clip.trivial", at + ": expected verdict " + rv + why + ", got " + (sv.empty() ? "none" : sv) + " (E12)");
        if (rv == "accept") unreached({"clip.output"}, at);
        return false;
      }
      if (differ_in(r, s, {"outside"}, geom_tol, d)) {
        fail("clip.trivial", at + ": " + d.text() + " (E12)");
        return false;
      }
      ok("clip.trivial");
      return true;
    }
    // Clipped, plane by plane (E13), in E11's order; a plane a record leaves out changed nothing.
    std::map<std::string, const Json*> rp, sp;
    for (const Json& pl : array_or_empty(field(&r, "planes"))) rp.emplace(as_str(field(&pl, "plane")), &pl);
    for (const Json& pl : array_or_empty(field(&s, "planes"))) sp.emplace(as_str(field(&pl, "plane")), &pl);
    const Json* rpoly = field(&r, "clip");
    const Json* spoly = field(&s, "clip");
    for (int k = 0; k < 6; ++k) {
      const Json* a = rp.count(kPlaneNames[k]) ? rp[kPlaneNames[k]] : nullptr;
      const Json* b = sp.count(kPlaneNames[k]) ? sp[kPlaneNames[k]] : nullptr;
      if (!a && !b) continue;
      const std::string where = at + ", plane " + kPlaneNames[k] + " (" + kBoundaryNames[k] + ")";
      const size_t before = check("clip.crossings").failed;
      if (!crossings(array_or_empty(field(a, "crossings")), array_or_empty(field(b, "crossings")), where, rpoly, spoly)) {
        if (check("clip.crossings").failed > before && has_crossings(r, "attributes")) unreached({"clip.attributes"}, where);
        unreached({"clip.output"}, where);
        return false;
      }
      if (a) rpoly = field(a, "after");
      if (b) spoly = field(b, "after");
      const std::string diff = rpoly && spoly ? polygon_difference(*rpoly, *spoly, false) : std::string(rpoly ? "no polygon" : "");
      if (!diff.empty()) {
        fail("clip.output", where + ": the polygon after it: " + diff);
        return false;
      }
    }
    if (rv != sv) {
      fail("clip.output", at + ": expected verdict " + rv + ", got " + (sv.empty() ? "none" : sv));
      return false;
    }
    ok("clip.output");
    return true;
  }

  // One plane's crossings: matched by their new vertex, so the order a clipper walks the edges in
  // does not matter; then b0, b1, t and the attributes of each.
  // `before`, `sbefore`: the polygons before this plane, whose corners the edges name.
  bool crossings(const Json& a, const Json& b, const std::string& where, const Json* before, const Json* sbefore) {
    std::vector<int> match(a.size(), -1);
    std::vector<bool> used(b.size(), false);
    for (size_t k = 0; k < a.size(); ++k)
      for (size_t m = 0; m < b.size(); ++m)
        if (!used[m] && field(&a[k], "vertex") && field(&b[m], "vertex") && same_geom(*field(&a[k], "vertex"), *field(&b[m], "vertex"))) {
          match[k] = int(m), used[m] = true;
          break;
        }
    auto edge = [](const Json& c) { return show(field(&c, "edge") ? *field(&c, "edge") : Json(), 6); };
    for (size_t k = 0; k < a.size(); ++k) {
      if (match[k] >= 0) continue;
      size_t m = 0;
      while (m < b.size() && used[m]) ++m;
      const Json* t = field(&a[k], "t");
      if (m == b.size()) {
        fail("clip.crossings", where + ": expected a crossing on edge " + edge(a[k]) + " (t = " + (t ? show(*t, 6) : "?") + "), got none");
        return false;
      }
      Diff d;
      if (!differ_in(a[k], b[m], {"b0", "b1", "t", "vertex"}, geom_tol, d)) d = {"vertex", field(&a[k], "vertex"), field(&b[m], "vertex"), false};
      Divergence v = divergence("clip.crossings", d, &a[k], &b[m]);
      // The edges name the same corners only where both polygons start at the same one.
      if (before && sbefore && same_geom(*before, *sbefore)) v.before = before;
      fail("clip.crossings", with_diagnosis(where + ", edge " + edge(a[k]) + ": " + crossing_text(d), v));
      return false;
    }
    for (size_t m = 0; m < b.size(); ++m)
      if (!used[m]) {
        const Json* t = field(&b[m], "t");
        fail("clip.crossings", where + ": an extra crossing on edge " + edge(b[m]) + " (t = " + (t ? show(*t, 6) : "?") + "); the reference has " +
                                   std::to_string(a.size()) + " there");
        return false;
      }
    for (size_t k = 0; k < a.size(); ++k) {
      const Json& x = a[k];
      const Json& y = b[size_t(match[k])];
      Diff d;
      if (differ_in(x, y, {"b0", "b1", "t"}, geom_tol, d)) {
        fail("clip.crossings", with_diagnosis(where + ", edge " + edge(x) + ": " + crossing_text(d), divergence("clip.crossings", d, &x, &y)));
        return false;
      }
      ok("clip.crossings");
      if (field(&x, "attributes") || field(&y, "attributes")) {
        if (differ_in(x, y, {"attributes"}, geom_tol, d)) {
          fail("clip.attributes", where + ", edge " + edge(x) + ": " + d.text() + " (the same t as the position, E13)");
          return false;
        }
        ok("clip.attributes");
      }
    }
    return true;
  }

  // Does any crossing of this clip record have `key`?
  static bool has_crossings(const Json& r, const char* key) {
    for (const Json& pl : array_or_empty(field(&r, "planes")))
      for (const Json& c : array_or_empty(field(&pl, "crossings")))
        if (field(&c, key)) return true;
    return false;
  }

  // "expected t = 0.25, got 0.75", as a learner reads it; other fields as the generic text.
  static std::string crossing_text(const Diff& d) {
    if (!d.expected || !d.got || !d.expected->is_number() || !d.got->is_number()) return d.text();
    auto [a, b] = show_pair(*d.expected, *d.got);
    return "expected " + d.path + " = " + a + ", got " + b;
  }

  // What clip passed on is what the screen stage received: its records' clip coordinates.
  bool clip_passed_on(const Json& r, int64_t p, const std::string& at, bool have, const Index& rs, const Index& ss) {
    if (!have) return true;
    auto a = rs.find(p), b = ss.find(p);
    if ((a == rs.end()) != (b == ss.end())) {
      fail("clip.output", at + ": " + (a == rs.end() ? "passed on to screen, but the reference's verdict " + as_str(field(&r, "verdict")) + " passes nothing on"
                                                      : "not passed on to screen (05-screen.json), but the reference passes it on"));
      return false;
    }
    if (a == rs.end()) return true;
    Json ca = Json::array(), cb = Json::array();
    for (const Json& v : array_or_empty(field(a->second, "vertices"))) ca.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
    for (const Json& v : array_or_empty(field(b->second, "vertices"))) cb.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
    const std::string diff = polygon_difference(ca, cb, false);
    if (!diff.empty()) {
      fail("clip.output", at + ": the polygon the screen stage received (05-screen.json): " + diff);
      return false;
    }
    if (as_str(field(&r, "verdict")) == "accept") ok("clip.output");  // clipped ones were counted after their planes
    return true;
  }

  // ---- screen: E14, E15 ----

  void screen() {
    const Json *R, *S;
    if (!load(Stage::Screen, R, S)) return;
    const Index sub = by_polygon(*S);
    const Json* rh = header(ref_, Stage::Raster, "polygons");
    const Json* sh = traced(sman_, Stage::Raster) ? header(sub_, Stage::Raster, "polygons") : nullptr;
    const Index rsnap = rh ? by_polygon(*rh) : Index{}, ssnap = sh ? by_polygon(*sh) : Index{};
    for (const Json& r : *R) {
      const auto p = as_int(field(&r, "polygon"));
      if (!p || bad(*p)) continue;
      const std::string at = "screen: polygon " + std::to_string(*p);
      auto it = sub.find(*p);
      if (it == sub.end()) {
        fail("screen.divide", at + ": no record in 05-screen.json");
        bad_.insert(*p);
        continue;
      }
      if (!screen_polygon(r, *it->second, at) || !screen_passed_on(*p, at, rh && sh, rsnap, ssnap)) bad_.insert(*p);
    }
  }

  bool screen_polygon(const Json& r, const Json& s, const std::string& at) {
    const Json& a = array_or_empty(field(&r, "vertices"));
    const Json& b = array_or_empty(field(&s, "vertices"));
    Json ca = Json::array(), cb = Json::array();
    for (const Json& v : a) ca.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
    for (const Json& v : b) cb.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
    const int rot = rotation(ca, cb, same_geom);
    if (rot < 0) {
      fail("screen.divide", at + ": its input (the clip coordinates it lists) differs: " + polygon_difference(ca, cb, false));
      unreached({"screen.viewport"}, at);
      return false;
    }
    for (size_t k = 0; k < a.size(); ++k) {
      const Json& x = a[k];
      const Json& y = b[(k + size_t(rot)) % b.size()];
      const std::string corner = at + ", corner " + std::to_string(k);
      Diff d;
      if (differ_in(x, y, {"ndc", "inv_w"}, geom_tol, d)) {
        fail("screen.divide", with_diagnosis(corner + ": " + d.text() + (d.path == "ndc" ? " (E14: xs = x/w, ys = y/w, zs = z/w)" : " (1/w)"),
                                             divergence("screen.divide", d, &x, &y)));
        unreached({"screen.viewport"}, corner);
        if (field(&x, "attributes")) unreached({"screen.attributes"}, corner);
        return false;
      }
      if (differ_in(x, y, {"pixel"}, geom_tol, d)) {
        Divergence v = divergence("screen.viewport", d, &x, &y);
        v.width = W_, v.height = H_;
        fail("screen.viewport", with_diagnosis(corner + ": " + d.text() + " (E15: px = (xs + 1)/2 W, py = (1 - ys)/2 H)", v));
        if (field(&x, "attributes")) unreached({"screen.attributes"}, corner);
        return false;
      }
      if (differ_in(x, y, {"attributes"}, geom_tol, d)) {
        fail("screen.attributes", corner + ": " + d.text());
        return false;
      }
      if (field(&x, "attributes")) ok("screen.attributes");
    }
    ok("screen.divide");
    ok("screen.viewport");
    return true;
  }

  // What screen passed on is what the rasterizer snapped (06-raster.json's header).
  bool screen_passed_on(int64_t p, const std::string& at, bool have, const Index& rs, const Index& ss) {
    if (!have) return true;
    auto a = rs.find(p), b = ss.find(p);
    if ((a == rs.end()) != (b == ss.end())) {
      fail("screen.viewport", at + ": the rasterizer " + std::string(a == rs.end() ? "received it, but not the reference's" : "did not receive it (06-raster.json)"));
      return false;
    }
    if (a == rs.end()) return true;
    const char* key = field(a->second, "snapped") ? "snapped" : "vertices";
    const Json* x = field(a->second, key);
    const Json* y = field(b->second, key);
    std::string diff = x && y ? polygon_difference(*x, *y, true) : x ? std::string("no corners") : "";
    if (diff.empty()) {
      Diff d;
      if (differ_in(*a->second, *b->second, {"area2", "winding"}, geom_tol, d)) diff = d.text();
    }
    if (!diff.empty()) {
      fail("screen.viewport", at + ": as the rasterizer snapped it (06-raster.json, 1/256 pixel): " + diff);
      return false;
    }
    return true;
  }

  // ---- raster: E16, E17, E18, E20 ----

  using Spans = std::map<int64_t, std::map<int64_t, const Json*>>;  // polygon -> scanline -> span
  static Spans spans_of(const Json* records) {
    Spans out;
    for (const Json& r : array_or_empty(records)) {
      auto p = as_int(field(&r, "polygon")), y = as_int(field(&r, "scanline"));
      if (p && y) out[*p].emplace(*y, &r);
    }
    return out;
  }

  void raster() {
    const Json *R, *S;
    if (!load(Stage::Raster, R, S)) return;
    const Spans ref = spans_of(R), sub = spans_of(S);
    const Json* rd = records(ref_, rman_, Stage::Depth);
    const Json* sd = records(sub_, sman_, Stage::Depth);
    const Index rdepth = rd ? by_polygon(*rd) : Index{}, sdepth = sd ? by_polygon(*sd) : Index{};
    std::set<int64_t> polygons;
    for (const auto& [p, s] : ref) polygons.insert(p);
    for (const auto& [p, s] : sub) polygons.insert(p);
    for (int64_t p : polygons) {
      if (bad(p)) continue;
      static const std::map<int64_t, const Json*> none;
      const auto& a = ref.count(p) ? ref.at(p) : none;
      const auto& b = sub.count(p) ? sub.at(p) : none;
      bool good = raster_polygon(p, a, b);
      if (good && rd && sd) good = raster_passed_on(p, rdepth, sdepth);
      if (!good) bad_.insert(p);
    }
  }

  bool raster_polygon(int64_t p, const std::map<int64_t, const Json*>& a, const std::map<int64_t, const Json*>& b) {
    std::set<int64_t> rows;
    for (const auto& [y, r] : a) rows.insert(y);
    for (const auto& [y, r] : b) rows.insert(y);
    for (int64_t y : rows) {
      const std::string at = "raster: scanline " + std::to_string(y) + " of polygon " + std::to_string(p);
      auto ra = a.find(y), rb = b.find(y);
      const bool attrs = ra != a.end() && field(ra->second, "at_xstart");
      auto rest = [&](std::initializer_list<const char*> ids) {
        for (const char* id : ids)
          if (std::string(id) != "raster.attributes" || attrs) unreached({id}, at);
      };
      auto range = [](const Json* s) {
        return std::make_pair(as_int(field(s, "first")).value_or(0), as_int(field(s, "last")).value_or(-1));
      };
      if (rb != b.end())
        if (const std::string why = not_whole_numbers(*rb->second, {"first", "last"}); !why.empty()) {
          fail("raster.coverage", at + ": " + why);
          rest({"raster.edges", "raster.depth", "raster.attributes"});
          return false;
        }
      if (rb == b.end()) {
        auto [f, l] = range(ra->second);
        fail("raster.coverage", coverage_diagnosed(at + ": " + interval_text(f, l, "MISSING") + " (no span in the submission)", ra->second, nullptr, {{f, l}}, {}));
        rest({"raster.edges", "raster.depth", "raster.attributes"});
        return false;
      }
      if (ra == a.end()) {
        auto [f, l] = range(rb->second);
        fail("raster.coverage", coverage_diagnosed(at + ": " + interval_text(f, l, "EXTRA") + " (the reference has no span there)", nullptr, rb->second, {}, {{f, l}}));
        return false;
      }
      auto [f0, l0] = range(ra->second);
      auto [f1, l1] = range(rb->second);
      const auto missing = minus(f0, l0, f1, l1), extra = minus(f1, l1, f0, l0);
      if (!missing.empty() || !extra.empty()) {
        std::string what;
        for (auto [x0, x1] : missing) what += (what.empty() ? "" : ", ") + interval_text(x0, x1, "MISSING");
        for (auto [x0, x1] : extra) what += (what.empty() ? "" : ", ") + interval_text(x0, x1, "EXTRA");
        fail("raster.coverage", coverage_diagnosed(at + ": " + what, ra->second, rb->second, missing, extra));
        rest({"raster.edges", "raster.depth", "raster.attributes"});
        return false;
      }
      ok("raster.coverage");
      Diff d;
      if (differ_in(*ra->second, *rb->second, {"xstart", "xend"}, geom_tol, d)) {
        fail("raster.edges", with_diagnosis(at + ": " + d.text() + " (E16)", divergence("raster.edges", d, ra->second, rb->second)));
        rest({"raster.depth", "raster.attributes"});
        return false;
      }
      ok("raster.edges");
      if (differ_in(*ra->second, *rb->second, {"z"}, geom_tol, d)) {
        fail("raster.depth", at + ": " + d.text() + " (the depth at xstart and xend, E18)");
        rest({"raster.attributes"});
        return false;
      }
      ok("raster.depth");
      if (differ_in(*ra->second, *rb->second, {"at_xstart", "at_xend"}, geom_tol, d)) {
        fail("raster.attributes", at + ": " + d.text() + " (E20)");
        return false;
      }
      if (field(ra->second, "at_xstart")) ok("raster.attributes");
    }
    return true;
  }

  using Intervals = std::vector<std::pair<int64_t, int64_t>>;
  std::string coverage_diagnosed(const std::string& message, const Json* r, const Json* s, const Intervals& missing, const Intervals& extra) {
    Divergence v;
    v.check = "raster.coverage", v.ref = r, v.sub = s, v.missing = missing, v.extra = extra, v.width = W_;
    return with_diagnosis(message, v);
  }

  // What raster passed on is what the depth stage received: its fragments.
  bool raster_passed_on(int64_t p, const Index& rd, const Index& sd) {
    auto a = rd.find(p), b = sd.find(p);
    const std::string at = "raster: polygon " + std::to_string(p);
    if (a == rd.end() || b == sd.end()) {
      if ((a == rd.end()) != (b == sd.end())) {
        fail("raster.coverage", at + ": the depth stage " + std::string(a == rd.end() ? "received fragments of it, the reference's none" : "received no fragments of it"));
        return false;
      }
      return true;
    }
    const auto fa = as_int(field(a->second, "fragments")), fb = as_int(field(b->second, "fragments"));
    if (fa != fb) {
      fail("raster.coverage", at + ": the depth stage received " + (fb ? std::to_string(*fb) : std::string("?")) + " fragments, expected " +
                                  (fa ? std::to_string(*fa) : std::string("?")));
      return false;
    }
    std::set<std::pair<int, int>> pa, pb;  // (row, column)
    for (const Json& f : array_or_empty(field(a->second, "window_fragments")))
      if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) pa.insert({q->second, q->first});
    for (const Json& f : array_or_empty(field(b->second, "window_fragments")))
      if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) pb.insert({q->second, q->first});
    if (pa != pb) {
      std::vector<std::pair<int, int>> diff;
      std::set_symmetric_difference(pa.begin(), pa.end(), pb.begin(), pb.end(), std::back_inserter(diff));
      const auto [j, i] = diff.front();
      fail("raster.coverage", "raster: scanline " + std::to_string(j) + " of polygon " + std::to_string(p) + ": pixel " + std::to_string(i) +
                                  (pa.count({j, i}) ? " MISSING" : " EXTRA") + " (among the fragments the depth stage received)");
      return false;
    }
    return true;
  }

  // Every pixel a left-out polygon touches, in either trace, is left out of depth and shade.
  void mark_pixels_of_bad_polygons() {
    if (bad_.empty()) return;
    for (const TraceFolder* f : {&ref_, &sub_}) {
      const Json* man = f == &ref_ ? rman_ : sman_;
      for (const Json& r : array_or_empty(records(*f, man, Stage::Raster))) {
        auto p = as_int(field(&r, "polygon")), y = as_int(field(&r, "scanline"));
        if (!p || !y || !bad(*p) || *y < 0 || *y >= H_) continue;
        const int64_t x0 = std::max<int64_t>(0, as_int(field(&r, "first")).value_or(0));
        const int64_t x1 = std::min<int64_t>(W_ - 1, as_int(field(&r, "last")).value_or(-1));
        for (int64_t i = x0; i <= x1; ++i) set_bad_px(int(i), int(*y));
      }
      for (const Json& r : array_or_empty(records(*f, man, Stage::Depth))) {
        auto p = as_int(field(&r, "polygon"));
        if (!p || !bad(*p)) continue;
        for (const Json& fr : array_or_empty(field(&r, "window_fragments")))
          if (auto q = as_pixel(field(&fr, "pixel"), W_, H_)) set_bad_px(q->first, q->second);
      }
    }
  }

  // ---- depth: E18, E19 ----

  using Fragments = std::map<std::tuple<int64_t, int, int>, const Json*>;  // (polygon, i, j)
  Fragments shade_fragments(const TraceFolder& f) {
    Fragments out;
    const Json* list = header(f, Stage::Shade, "window_fragments");
    for (const Json& fr : array_or_empty(list)) {
      auto p = as_int(field(&fr, "polygon"));
      auto q = as_pixel(field(&fr, "pixel"), W_, H_);
      if (p && q) out.emplace(std::make_tuple(*p, q->first, q->second), &fr);
    }
    return out;
  }

  void depth() {
    const Json *R, *S;
    if (!load(Stage::Depth, R, S)) return;
    const Index sub = by_polygon(*S);
    const bool shade_both = traced(rman_, Stage::Shade) && traced(sman_, Stage::Shade);
    const Fragments rshown = shade_both ? shade_fragments(ref_) : Fragments{}, sshown = shade_both ? shade_fragments(sub_) : Fragments{};
    const Spans rspans = spans_of(records(ref_, rman_, Stage::Raster));
    for (const Json& r : *R) {
      const auto p = as_int(field(&r, "polygon"));
      if (!p || bad(*p)) continue;
      const std::string at = "depth: polygon " + std::to_string(*p);
      auto it = sub.find(*p);
      if (it == sub.end()) {
        fail("depth.buffer", at + ": no record in 07-depth.json");
        for (const Json& f : array_or_empty(field(&r, "window_fragments")))
          if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) set_bad_px(q->first, q->second);
        continue;
      }
      const Json& s = *it->second;
      // Were all of this polygon's pixels still comparable before it? Then its counts must agree.
      bool clean = complete_;
      if (rspans.count(*p))
        for (const auto& [y, span] : rspans.at(*p)) {
          if (y < 0 || y >= H_) continue;
          const int64_t x0 = std::max<int64_t>(0, as_int(field(span, "first")).value_or(0));
          const int64_t x1 = std::min<int64_t>(W_ - 1, as_int(field(span, "last")).value_or(-1));
          for (int64_t i = x0; i <= x1; ++i) clean &= !bad_px(int(i), int(y));
        }
      std::map<std::pair<int, int>, const Json*> sf;
      for (const Json& f : array_or_empty(field(&s, "window_fragments")))
        if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) sf.emplace(*q, &f);
      bool polygon_ok = true;
      for (const Json& f : array_or_empty(field(&r, "window_fragments"))) {
        auto q = as_pixel(field(&f, "pixel"), W_, H_);
        if (!q) continue;
        if (bad_px(q->first, q->second)) {
          clean = false;
          continue;
        }
        const std::string px = at + ", pixel (" + std::to_string(q->first) + ", " + std::to_string(q->second) + ")";
        auto g = sf.find(*q);
        if (g == sf.end()) {
          fail("depth.z", px + ": no fragment in the submission's 07-depth.json");
          set_bad_px(q->first, q->second), polygon_ok = false;
          continue;
        }
        const Json* span = nullptr;
        if (auto ps = rspans.find(*p); ps != rspans.end())
          if (auto row = ps->second.find(q->second); row != ps->second.end()) span = row->second;
        if (!fragment(f, *g->second, px, span, as_str(field(&r, "eq")) == "E19")) {
          set_bad_px(q->first, q->second), polygon_ok = false;
          continue;
        }
      }
      if (clean && polygon_ok) {
        Diff d;
        if (differ_in(r, s, {"fragments", "kept", "rejected"}, geom_tol, d)) fail("depth.buffer", at + ": " + d.text());
        else ok("depth.buffer");
      } else if (clean) {
        unreached({"depth.buffer"}, at);
      }
    }
    // Which fragment each pixel shows (E19's outcome), as the shade stage was told: once every
    // polygon is in, where the depth test agreed all along.
    if (shade_both)
      for (const auto& [key, f] : rshown) {
        const auto [p, i, j] = key;
        if (bad(p) || bad_px(i, j)) continue;
        auto b = sshown.find(key);
        const Json* va = field(f, "visible");
        const Json* vb = b == sshown.end() ? nullptr : field(b->second, "visible");
        if (va && (!vb || *va != *vb)) {
          const bool shown = va->is_boolean() && va->get<bool>();
          fail("depth.buffer", "depth: polygon " + std::to_string(p) + ", pixel (" + std::to_string(i) + ", " + std::to_string(j) + "): expected this fragment " +
                                   (shown ? "to be the one the pixel shows" : "to be hidden by a later one") + ", but the shade stage was told otherwise (08-shade.json \"visible\")");
          set_bad_px(i, j);
        }
      }
    final_depth();
  }

  // One fragment (E18, E19); `span` is the reference's span it is on, `tested` whether the
  // reference applied E19 to this polygon (not E18 alone).
  bool fragment(const Json& a, const Json& b, const std::string& px, const Json* span, bool tested) {
    Diff d;
    if (differ_in(a, b, {"z"}, depth_tol, d)) {
      fail("depth.z", with_diagnosis(px + ": " + d.text() + " (E18: z interpolated linearly in screen space)", depth_divergence(d, a, b, span)));
      unreached({"depth.test"}, px);
      return false;
    }
    ok("depth.z");
    const Json* za = field(&a, "Z_before");
    const Json* zb = field(&b, "Z_before");
    if (differ_in(a, b, {"Z_before"}, depth_tol, d)) {
      fail("depth.test", with_diagnosis(px + ": the z-buffer before this fragment: " + d.text().substr(d.text().find("expected")),
                                        divergence("depth.test", d, &a, &b)));
      return false;
    }
    const Json* ka = field(&a, "kept");
    const Json* kb = field(&b, "kept");
    if (ka && (!kb || *ka != *kb)) {
      const bool kept = ka->is_boolean() && ka->get<bool>();
      const std::string z = field(&a, "z") ? show(*field(&a, "z"), 9) : "?";
      const std::string Z = za ? show(*za, 9) : "?";
      (void)zb;
      Divergence v = divergence("depth.test", {"kept", ka, kb}, &a, &b);
      v.depth_test = tested;
      fail("depth.test", with_diagnosis(px + ": z = " + z + " against Z = " + Z + ": expected " + (kept ? "kept" : "rejected") + ", got " +
                                            (kept ? "rejected" : "kept") + " (E19: kept iff z < Z)", v));
      return false;
    }
    ok("depth.test");
    return true;
  }

  // depth.z's diagnosis also reads the span's ends, E10's P (for 1/ze, E14 undone) and the buffer's format.
  Divergence depth_divergence(const Diff& d, const Json& a, const Json& b, const Json* span) {
    Divergence v = divergence("depth.z", d, &a, &b);
    v.span = span;
    v.depth_format = as_str(header(ref_, Stage::Depth, "format"));
    const Json* P = header(ref_, Stage::Clip, "P");
    if (P && P->is_array() && P->size() == 4 && numeric_array((*P)[2]) && numeric_array((*P)[3]) && (*P)[2].size() == 4 && (*P)[3].size() == 4 &&
        (*P)[2][2].get<double>() != 0)
      v.far_ratio = (*P)[3][2].get<double>() / (*P)[2][2].get<double>();
    return v;
  }

  void final_depth() {
    Image a, b;
    if (ref_.size("depth.exr") < 0) return;
    const std::string ea = read_image(ref_, "depth.exr", scratch_, 0, 16 * W_ * H_, a);
    if (!ea.empty()) throw std::runtime_error("the reference trace: " + ea);
    const std::string eb = read_image(sub_, "depth.exr", scratch_, a.width, a.height, b);
    if (!eb.empty()) {
      fail("depth.buffer", "depth: " + eb);
      return;
    }
    if (a.width != W_ || a.height != H_) return;  // a resolved image of several samples per pixel: not the grid the stages drew
    size_t compared = 0;
    for (int j = 0; j < H_; ++j)
      for (int i = 0; i < W_; ++i) {
        if (bad_px(i, j)) continue;
        const float za = a.pixels[(size_t(j) * W_ + i) * 3], zb = b.pixels[(size_t(j) * W_ + i) * 3];
        if (!close(za, zb, in_force(kDepthId))) {
          fail("depth.buffer", "depth: the final z-buffer (depth.exr) at pixel (" + std::to_string(i) + ", " + std::to_string(j) + "): expected " +
                                   show_pair(Json(double(za)), Json(double(zb))).first + ", got " + show_pair(Json(double(za)), Json(double(zb))).second);
          set_bad_px(i, j);
          continue;
        }
        ++compared;
      }
    if (compared) ok("depth.buffer");
  }

  // ---- shade: E21, E22, E24-E26 ----

  void shade() {
    const Json *R, *S;
    if (!load(Stage::Shade, R, S)) return;
    const Index sub = by_polygon(*S);
    for (const Json& r : *R) {
      const auto p = as_int(field(&r, "polygon"));
      if (!p || bad(*p)) continue;
      const std::string at = "shade: polygon " + std::to_string(*p);
      auto it = sub.find(*p);
      if (it == sub.end()) {
        fail("shade.terms", at + ": no record in 08-shade.json");
        continue;
      }
      Diff d;
      if (differ(r, *it->second, "", shade_tol, "", d)) fail("shade.terms", with_diagnosis(at + ": " + d.text(), divergence("shade.terms", d, &r, it->second)));
      else ok("shade.terms");
    }
    const Fragments sf = shade_fragments(sub_);
    const Json* list = header(ref_, Stage::Shade, "window_fragments");
    for (const Json& f : array_or_empty(list)) {
      auto p = as_int(field(&f, "polygon"));
      auto q = as_pixel(field(&f, "pixel"), W_, H_);
      if (!p || !q || bad(*p) || bad_px(q->first, q->second)) continue;
      const std::string at = "shade: polygon " + std::to_string(*p) + ", pixel (" + std::to_string(q->first) + ", " + std::to_string(q->second) + ")";
      auto g = sf.find({*p, q->first, q->second});
      if (g == sf.end()) {
        fail("shade.values", at + ": no fragment in the submission's 08-shade.json window_fragments");
        continue;
      }
      Diff d;
      if (differ_in(f, *g->second, {"shading", "eq", "eq_interpolation", "xs", "xa", "xb", "values", "uv", "texel"}, shade_tol, d)) {
        fail("shade.values", at + ": " + d.text());
        if (field(&f, "reflection")) unreached({"shade.terms"}, at);
        unreached({"shade.colour"}, at);
        set_bad_px(q->first, q->second);
        continue;
      }
      if (field(&f, "values")) ok("shade.values");
      if (differ_in(f, *g->second, {"reflection"}, shade_tol, d)) {
        fail("shade.terms", with_diagnosis(at + ": " + d.text() + " (E24 at this pixel)", divergence("shade.terms", d, &f, g->second)));
        unreached({"shade.colour"}, at);
        set_bad_px(q->first, q->second);
        continue;
      }
      if (field(&f, "reflection")) ok("shade.terms");
      if (differ_in(f, *g->second, {"colour"}, shade_tol, d)) {
        fail("shade.colour", at + ": " + d.text());
        set_bad_px(q->first, q->second);
        continue;
      }
      ok("shade.colour");
    }
    final_colour();
  }

  void final_colour() {
    Image a, b;
    if (ref_.size("colour.png") < 0) return;
    const std::string ea = read_image(ref_, "colour.png", scratch_, 0, 16 * W_ * H_, a);
    if (!ea.empty()) throw std::runtime_error("the reference trace: " + ea);
    const std::string eb = read_image(sub_, "colour.png", scratch_, a.width, a.height, b);
    if (!eb.empty()) {
      fail("shade.colour", "shade: " + eb);
      return;
    }
    if (a.width != W_ || a.height != H_) return;
    size_t compared = 0;
    for (int j = 0; j < H_; ++j)
      for (int i = 0; i < W_; ++i) {
        if (bad_px(i, j)) continue;
        const float* x = &a.pixels[(size_t(j) * W_ + i) * 3];
        const float* y = &b.pixels[(size_t(j) * W_ + i) * 3];
        bool same = true;
        for (int c = 0; c < 3; ++c) same &= std::fabs(double(x[c]) - double(y[c])) * 255.0 <= in_force(kPngId).abs + 1e-3;
        if (!same) {
          auto rgb = [](const float* v) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "(%ld, %ld, %ld)", std::lround(v[0] * 255), std::lround(v[1] * 255), std::lround(v[2] * 255));
            return std::string(buf);
          };
          fail("shade.colour", "shade: the final image (colour.png) at pixel (" + std::to_string(i) + ", " + std::to_string(j) + "): expected " +
                                   rgb(x) + ", got " + rgb(y));
          continue;
        }
        ++compared;
      }
    if (compared) ok("shade.colour");
  }
};

}  // namespace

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
    if (c.failed) c.status = Status::Fail;
    else if (owed ? c.exercised == 0 : c.compared == 0) c.status = Status::Skipped;
    else if (c.compared) c.status = Status::Pass;
    else {
      c.status = Status::Fail, c.failed = 1;
      if (c.message.empty())
        c.message = "not compared: each of the reference's " + std::to_string(c.exercised) + " items for it diverged in an earlier stage (first: " +
                    r.first + ")";
      if (r.first.empty()) r.first = c.message;
    }
    if (c.status == Status::Skipped)
      c.message = owed && !owed->checks[k].message.empty() ? owed->checks[k].message : "nothing of this kind in the scene";
  }
}

SceneResult failed_scene(const std::string& name, const std::string& error, const std::string& output) {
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
  r.first.clear();
  for (CheckResult& c : r.checks) {
    if (c.status != Status::Fail) continue;
    const CheckInfo* info = find_check(c.id);
    if (failed_outright) c.message = r.error;
    else c.message = std::string(stage_name(info->stage)) + ": " + c.id + (c.message.rfind("not compared", 0) == 0 ? " not compared" : " diverges") + hidden;
    if (r.first.empty()) r.first = c.message;
  }
}

SceneResult compare_traces(const TraceFolder& reference, const TraceFolder& submission, const std::string& name,
                           const std::string& scratch, const ToleranceOverrides& overrides) {
  const InForce guard(overrides);
  SceneResult owed = blank(name);
  Comparer(reference, reference, owed, scratch).run();
  SceneResult r = blank(name);
  Comparer(reference, submission, r, scratch).run();
  settle(r, &owed);
  return r;
}

}  // namespace pt::grade
