// The grader's comparison of the screen stage (E14, E15): its checks, record by record.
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

void Comparer::screen() {
  const Json *R, *S;
  if (!load(Stage::Screen, R, S)) return;
  const Index sub = by_polygon(*S);
  const Json* rh = header(ref_, Stage::Raster, "polygons");
  const Json* sh = traced(sman_, Stage::Raster) ? header(sub_, Stage::Raster, "polygons") : nullptr;
  const Index rsnap = rh ? by_polygon(*rh) : Index{}, ssnap = sh ? by_polygon(*sh) : Index{};
  each_polygon(
      Stage::Screen, *R, sub, "screen.divide", true,
      [&](int64_t p, const Json& r, const Json& s, const std::string& at) {
        if (!screen_polygon(r, s, at) || !screen_passed_on(p, at, rh && sh, rsnap, ssnap))
          bad_.insert(p);
      },
      [&](int64_t p, const Json&) { bad_.insert(p); });
}

bool Comparer::screen_polygon(const Json& r, const Json& s, const std::string& at) {
  const Json& a = array_or_empty(field(&r, "vertices"));
  const Json& b = array_or_empty(field(&s, "vertices"));
  Json ca = Json::array(), cb = Json::array();
  for (const Json& v : a) ca.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
  for (const Json& v : b) cb.push_back(field(&v, "clip") ? *field(&v, "clip") : Json());
  const int rot = rotation(ca, cb, same_geom);
  if (rot < 0) {
    fail("screen.divide", at + ": its input (the clip coordinates it lists) differs: " +
                              polygon_difference(ca, cb, false));
    unreached({"screen.viewport"}, at);
    return false;
  }
  for (size_t k = 0; k < a.size(); ++k) {
    const Json& x = a[k];
    const Json& y = b[(k + size_t(rot)) % b.size()];
    const std::string corner = at + ", corner " + std::to_string(k);
    Diff d;
    if (differ_in(x, y, {"ndc", "inv_w"}, geom_tol, d)) {
      fail("screen.divide",
           with_diagnosis(corner + ": " + d.text() +
                              (d.path == "ndc" ? " (E14: xs = x/w, ys = y/w, zs = z/w)" : " (1/w)"),
                          divergence("screen.divide", d, &x, &y)));
      unreached({"screen.viewport"}, corner);
      if (field(&x, "attributes")) unreached({"screen.attributes"}, corner);
      return false;
    }
    if (differ_in(x, y, {"pixel"}, geom_tol, d)) {
      Divergence v = divergence("screen.viewport", d, &x, &y);
      v.width = W_, v.height = H_;
      fail("screen.viewport",
           with_diagnosis(corner + ": " + d.text() + " (E15: px = (xs + 1)/2 W, py = (1 - ys)/2 H)",
                          v));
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
bool Comparer::screen_passed_on(int64_t p, const std::string& at, bool have, const Index& rs,
                                const Index& ss) {
  if (!have) return true;
  auto a = rs.find(p), b = ss.find(p);
  if ((a == rs.end()) != (b == ss.end())) {
    fail("screen.viewport", at + ": the rasterizer " +
                                std::string(a == rs.end() ? "received it, but not the reference's"
                                                          : "did not receive it (06-raster.json)"));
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
    fail("screen.viewport",
         at + ": as the rasterizer snapped it (06-raster.json, 1/256 pixel): " + diff);
    return false;
  }
  return true;
}

}  // namespace pt::grade
