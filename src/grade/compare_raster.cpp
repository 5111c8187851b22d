// The grader's comparison of the raster stage (E16-E18, E20): its checks, record by record.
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

Comparer::Spans Comparer::spans_of(const Json* records) {
  Spans out;
  for (const Json& r : array_or_empty(records)) {
    auto p = as_int(field(&r, "polygon")), y = as_int(field(&r, "scanline"));
    if (p && y) out[*p].emplace(*y, &r);
  }
  return out;
}

void Comparer::raster() {
  const Json *R, *S;
  if (!load(Stage::Raster, R, S)) return;
  const Spans ref = spans_of(R), sub = spans_of(S);
  const PassedOn depth = passed_on(Stage::Depth);
  std::set<int64_t> polygons;
  for (const auto& [p, s] : ref) polygons.insert(p);
  for (const auto& [p, s] : sub) polygons.insert(p);
  for (int64_t p : polygons) {
    if (bad(p)) continue;
    static const std::map<int64_t, const Json*> none;
    const auto& a = ref.count(p) ? ref.at(p) : none;
    const auto& b = sub.count(p) ? sub.at(p) : none;
    bool good = raster_polygon(p, a, b);
    if (good && depth.both) good = raster_passed_on(p, depth.ref, depth.sub);
    if (!good) bad_.insert(p);
  }
}

bool Comparer::raster_polygon(int64_t p, const std::map<int64_t, const Json*>& a,
                              const std::map<int64_t, const Json*>& b) {
  std::set<int64_t> rows;
  for (const auto& [y, r] : a) rows.insert(y);
  for (const auto& [y, r] : b) rows.insert(y);
  for (int64_t y : rows) {
    const std::string at =
        "raster: scanline " + std::to_string(y) + " of polygon " + std::to_string(p);
    auto ra = a.find(y), rb = b.find(y);
    const bool attrs = ra != a.end() && field(ra->second, "at_xstart");
    auto rest = [&](std::initializer_list<const char*> ids) {
      for (const char* id : ids)
        if (std::string(id) != "raster.attributes" || attrs) unreached({id}, at);
    };
    auto range = [](const Json* s) {
      return std::make_pair(as_int(field(s, "first")).value_or(0),
                            as_int(field(s, "last")).value_or(-1));
    };
    if (rb != b.end())
      if (const std::string why = not_whole_numbers(*rb->second, {"first", "last"}); !why.empty()) {
        fail("raster.coverage", at + ": " + why);
        rest({"raster.edges", "raster.depth", "raster.attributes"});
        return false;
      }
    if (rb == b.end()) {
      auto [f, l] = range(ra->second);
      fail("raster.coverage", coverage_diagnosed(at + ": " + interval_text(f, l, "MISSING") +
                                                     " (no span in the submission)",
                                                 ra->second, nullptr, {{f, l}}, {}));
      rest({"raster.edges", "raster.depth", "raster.attributes"});
      return false;
    }
    if (ra == a.end()) {
      auto [f, l] = range(rb->second);
      fail("raster.coverage", coverage_diagnosed(at + ": " + interval_text(f, l, "EXTRA") +
                                                     " (the reference has no span there)",
                                                 nullptr, rb->second, {}, {{f, l}}));
      return false;
    }
    auto [f0, l0] = range(ra->second);
    auto [f1, l1] = range(rb->second);
    const auto missing = minus(f0, l0, f1, l1), extra = minus(f1, l1, f0, l0);
    if (!missing.empty() || !extra.empty()) {
      std::string what;
      for (auto [x0, x1] : missing)
        what += (what.empty() ? "" : ", ") + interval_text(x0, x1, "MISSING");
      for (auto [x0, x1] : extra)
        what += (what.empty() ? "" : ", ") + interval_text(x0, x1, "EXTRA");
      fail("raster.coverage",
           coverage_diagnosed(at + ": " + what, ra->second, rb->second, missing, extra));
      rest({"raster.edges", "raster.depth", "raster.attributes"});
      return false;
    }
    ok("raster.coverage");
    Diff d;
    if (differ_in(*ra->second, *rb->second, {"xstart", "xend"}, geom_tol, d)) {
      fail("raster.edges", with_diagnosis(at + ": " + d.text() + " (E16)",
                                          divergence("raster.edges", d, ra->second, rb->second)));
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

std::string Comparer::coverage_diagnosed(const std::string& message, const Json* r, const Json* s,
                                         const Intervals& missing, const Intervals& extra) {
  Divergence v;
  v.check = "raster.coverage", v.ref = r, v.sub = s, v.missing = missing, v.extra = extra,
  v.width = W_;
  return with_diagnosis(message, v);
}

// What raster passed on is what the depth stage received: its fragments.
bool Comparer::raster_passed_on(int64_t p, const Index& rd, const Index& sd) {
  auto a = rd.find(p), b = sd.find(p);
  const std::string at = "raster: polygon " + std::to_string(p);
  if (a == rd.end() || b == sd.end()) {
    if ((a == rd.end()) != (b == sd.end())) {
      fail("raster.coverage",
           at + ": the depth stage " +
               std::string(a == rd.end() ? "received fragments of it, the reference's none"
                                         : "received no fragments of it"));
      return false;
    }
    return true;
  }
  const auto fa = as_int(field(a->second, "fragments")), fb = as_int(field(b->second, "fragments"));
  if (fa != fb) {
    fail("raster.coverage",
         at + ": the depth stage received " + (fb ? std::to_string(*fb) : std::string("?")) +
             " fragments, expected " + (fa ? std::to_string(*fa) : std::string("?")));
    return false;
  }
  std::set<std::pair<int, int>> pa, pb;  // (row, column)
  for (const Json& f : array_or_empty(field(a->second, "window_fragments")))
    if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) pa.insert({q->second, q->first});
  for (const Json& f : array_or_empty(field(b->second, "window_fragments")))
    if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) pb.insert({q->second, q->first});
  if (pa != pb) {
    std::vector<std::pair<int, int>> diff;
    std::set_symmetric_difference(pa.begin(), pa.end(), pb.begin(), pb.end(),
                                  std::back_inserter(diff));
    const auto [j, i] = diff.front();
    fail("raster.coverage", "raster: scanline " + std::to_string(j) + " of polygon " +
                                std::to_string(p) + ": pixel " + std::to_string(i) +
                                (pa.count({j, i}) ? " MISSING" : " EXTRA") +
                                " (among the fragments the depth stage received)");
    return false;
  }
  return true;
}

// Every pixel a left-out polygon touches, in either trace, is left out of depth and shade.
void Comparer::mark_pixels_of_bad_polygons() {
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

}  // namespace pt::grade
