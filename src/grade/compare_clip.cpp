// The grader's comparison of the clip stage (E10-E13): its checks, record by record.
#include "grade/comparer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "base/boundaries.h"
#include "grade/diagnose.h"

namespace pt::grade {

void Comparer::clip() {
  const Json *R, *S;
  if (!load(Stage::Clip, R, S)) return;
  const Index sub = by_polygon(*S);
  const PassedOn screen = passed_on(Stage::Screen);
  each_polygon(
      Stage::Clip, *R, sub, "clip.output", true,
      [&](int64_t p, const Json& r, const Json& s, const std::string& at) {
        const bool good =
            clip_polygon(r, s, at) && clip_passed_on(r, p, at, screen.both, screen.ref, screen.sub);
        if (!good) bad_.insert(p);
      },
      [&](int64_t p, const Json&) { bad_.insert(p); });
  // A polygon the submission passed on that the reference clipped away or never had.
  for (const auto& [p, rec] : screen.sub)
    if (!bad(p) && screen.both && !screen.ref.count(p)) {
      fail("clip.output",
           "clip: polygon " + std::to_string(p) +
               ": passed on to screen, but the reference has no such polygon after clipping");
      bad_.insert(p);
    }
}

bool Comparer::clip_polygon(const Json& r, const Json& s, const std::string& at) {
  Diff d;
  if (differ_in(r, s, {"vertices", "eye", "clip", "boundaries"}, geom_tol, d)) {
    const char* what = d.path.rfind("clip", 0) == 0         ? " (clip coordinates, E10)"
                       : d.path.rfind("boundaries", 0) == 0 ? " (boundary values, E11)"
                                                            : "";
    fail("clip.project",
         with_diagnosis(at + ": " + d.text() + what, divergence("clip.project", d, &r, &s)));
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
      std::string why =
          rv == "reject" ? " (every corner is outside " +
                               show(field(&r, "outside") ? *field(&r, "outside") : Json(), 6) + ")"
          : rv == "accept" ? " (every corner is inside every plane)"
                           : "";
      fail("clip.trivial", at + ": expected verdict " + rv + why + ", got " +
                               (sv.empty() ? "none" : sv) + " (E12)");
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
  for (const Json& pl : array_or_empty(field(&r, "planes")))
    rp.emplace(as_str(field(&pl, "plane")), &pl);
  for (const Json& pl : array_or_empty(field(&s, "planes")))
    sp.emplace(as_str(field(&pl, "plane")), &pl);
  const Json* rpoly = field(&r, "clip");
  const Json* spoly = field(&s, "clip");
  for (int k = 0; k < 6; ++k) {
    const Json* a = rp.count(kPlaneNames[k]) ? rp[kPlaneNames[k]] : nullptr;
    const Json* b = sp.count(kPlaneNames[k]) ? sp[kPlaneNames[k]] : nullptr;
    if (!a && !b) continue;
    const std::string where = at + ", plane " + kPlaneNames[k] + " (" + kBoundaryNames[k] + ")";
    const size_t before = check("clip.crossings").failed;
    if (!crossings(array_or_empty(field(a, "crossings")), array_or_empty(field(b, "crossings")),
                   where, rpoly, spoly)) {
      if (check("clip.crossings").failed > before && has_crossings(r, "attributes"))
        unreached({"clip.attributes"}, where);
      unreached({"clip.output"}, where);
      return false;
    }
    if (a) rpoly = field(a, "after");
    if (b) spoly = field(b, "after");
    const std::string diff = rpoly && spoly ? polygon_difference(*rpoly, *spoly, false)
                                            : std::string(rpoly ? "no polygon" : "");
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
bool Comparer::crossings(const Json& a, const Json& b, const std::string& where, const Json* before,
                         const Json* sbefore) {
  std::vector<int> match(a.size(), -1);
  std::vector<bool> used(b.size(), false);
  for (size_t k = 0; k < a.size(); ++k)
    for (size_t m = 0; m < b.size(); ++m)
      if (!used[m] && field(&a[k], "vertex") && field(&b[m], "vertex") &&
          same_geom(*field(&a[k], "vertex"), *field(&b[m], "vertex"))) {
        match[k] = int(m), used[m] = true;
        break;
      }
  auto edge = [](const Json& c) {
    return show(field(&c, "edge") ? *field(&c, "edge") : Json(), 6);
  };
  for (size_t k = 0; k < a.size(); ++k) {
    if (match[k] >= 0) continue;
    size_t m = 0;
    while (m < b.size() && used[m]) ++m;
    const Json* t = field(&a[k], "t");
    if (m == b.size()) {
      fail("clip.crossings", where + ": expected a crossing on edge " + edge(a[k]) +
                                 " (t = " + (t ? show(*t, 6) : "?") + "), got none");
      return false;
    }
    Diff d;
    if (!differ_in(a[k], b[m], {"b0", "b1", "t", "vertex"}, geom_tol, d))
      d = {"vertex", field(&a[k], "vertex"), field(&b[m], "vertex"), false};
    Divergence v = divergence("clip.crossings", d, &a[k], &b[m]);
    // The edges name the same corners only where both polygons start at the same one.
    if (before && sbefore && same_geom(*before, *sbefore)) v.before = before;
    fail("clip.crossings",
         with_diagnosis(where + ", edge " + edge(a[k]) + ": " + crossing_text(d), v));
    return false;
  }
  for (size_t m = 0; m < b.size(); ++m)
    if (!used[m]) {
      const Json* t = field(&b[m], "t");
      fail("clip.crossings", where + ": an extra crossing on edge " + edge(b[m]) +
                                 " (t = " + (t ? show(*t, 6) : "?") + "); the reference has " +
                                 std::to_string(a.size()) + " there");
      return false;
    }
  for (size_t k = 0; k < a.size(); ++k) {
    const Json& x = a[k];
    const Json& y = b[size_t(match[k])];
    Diff d;
    if (differ_in(x, y, {"b0", "b1", "t"}, geom_tol, d)) {
      fail("clip.crossings", with_diagnosis(where + ", edge " + edge(x) + ": " + crossing_text(d),
                                            divergence("clip.crossings", d, &x, &y)));
      return false;
    }
    ok("clip.crossings");
    if (field(&x, "attributes") || field(&y, "attributes")) {
      if (differ_in(x, y, {"attributes"}, geom_tol, d)) {
        fail("clip.attributes",
             where + ", edge " + edge(x) + ": " + d.text() + " (the same t as the position, E13)");
        return false;
      }
      ok("clip.attributes");
    }
  }
  return true;
}

// Does any crossing of this clip record have `key`?
bool Comparer::has_crossings(const Json& r, const char* key) {
  for (const Json& pl : array_or_empty(field(&r, "planes")))
    for (const Json& c : array_or_empty(field(&pl, "crossings")))
      if (field(&c, key)) return true;
  return false;
}

// "expected t = 0.25, got 0.75", as a learner reads it; other fields as the generic text.
std::string Comparer::crossing_text(const Diff& d) {
  if (!d.expected || !d.got || !d.expected->is_number() || !d.got->is_number()) return d.text();
  auto [a, b] = show_pair(*d.expected, *d.got);
  return "expected " + d.path + " = " + a + ", got " + b;
}

// What clip passed on is what the screen stage received: its records' clip coordinates.
bool Comparer::clip_passed_on(const Json& r, int64_t p, const std::string& at, bool have,
                              const Index& rs, const Index& ss) {
  if (!have) return true;
  auto a = rs.find(p), b = ss.find(p);
  if ((a == rs.end()) != (b == ss.end())) {
    fail("clip.output",
         at + ": " +
             (a == rs.end()
                  ? "passed on to screen, but the reference's verdict " +
                        as_str(field(&r, "verdict")) + " passes nothing on"
                  : "not passed on to screen (05-screen.json), but the reference passes it on"));
    return false;
  }
  if (a == rs.end()) return true;
  Json ca = Json::array(), cb = Json::array();
  for (const Json& v : array_or_empty(field(a->second, "vertices")))
    ca.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
  for (const Json& v : array_or_empty(field(b->second, "vertices")))
    cb.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
  const std::string diff = polygon_difference(ca, cb, false);
  if (!diff.empty()) {
    fail("clip.output", at + ": the polygon the screen stage received (05-screen.json): " + diff);
    return false;
  }
  // clipped ones were counted after their planes
  if (as_str(field(&r, "verdict")) == "accept") ok("clip.output");
  return true;
}

}  // namespace pt::grade
