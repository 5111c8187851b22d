// The grader's comparison of the shade stage (E21, E22, E24-E26): its checks, record by record.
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

void Comparer::shade() {
  const Json *R, *S;
  if (!load(Stage::Shade, R, S)) return;
  const Index sub = by_polygon(*S);
  each_polygon(Stage::Shade, *R, sub, "shade.terms", true,
               [&](int64_t, const Json& r, const Json& s, const std::string& at) {
                 Diff d;
                 if (differ(r, s, "", shade_tol, "", d))
                   fail("shade.terms",
                        with_diagnosis(at + ": " + d.text(), divergence("shade.terms", d, &r, &s)));
                 else
                   ok("shade.terms");
               });
  const Fragments sf = shade_fragments(sub_);
  const Json* list = header(ref_, Stage::Shade, "window_fragments");
  for (const Json& f : array_or_empty(list)) {
    auto p = as_int(field(&f, "polygon"));
    auto q = as_pixel(field(&f, "pixel"), W_, H_);
    if (!p || !q || bad(*p) || bad_px(q->first, q->second)) continue;
    const std::string at = "shade: polygon " + std::to_string(*p) + ", pixel (" +
                           std::to_string(q->first) + ", " + std::to_string(q->second) + ")";
    auto g = sf.find({*p, q->first, q->second});
    if (g == sf.end()) {
      fail("shade.values", at + ": no fragment in the submission's 08-shade.json window_fragments");
      continue;
    }
    Diff d;
    if (differ_in(f, *g->second,
                  {"shading", "eq", "eq_interpolation", "xs", "xa", "xb", "values", "uv", "texel"},
                  shade_tol, d)) {
      fail("shade.values", at + ": " + d.text());
      if (field(&f, "reflection")) unreached({"shade.terms"}, at);
      unreached({"shade.colour"}, at);
      set_bad_px(q->first, q->second);
      continue;
    }
    if (field(&f, "values")) ok("shade.values");
    if (differ_in(f, *g->second, {"reflection"}, shade_tol, d)) {
      fail("shade.terms", with_diagnosis(at + ": " + d.text() + " (E24 at this pixel)",
                                         divergence("shade.terms", d, &f, g->second)));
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

void Comparer::final_colour() {
  Image a, b;
  if (!final_images("colour.png", "shade.colour", "shade", a, b)) return;
  size_t compared = 0;
  for (int j = 0; j < H_; ++j)
    for (int i = 0; i < W_; ++i) {
      if (bad_px(i, j)) continue;
      const float* x = &a.pixels[(size_t(j) * W_ + i) * 3];
      const float* y = &b.pixels[(size_t(j) * W_ + i) * 3];
      bool same = true;
      for (int c = 0; c < 3; ++c)
        same &= std::fabs(double(x[c]) - double(y[c])) * 255.0 <= in_force(kPngId).abs + 1e-3;
      if (!same) {
        auto rgb = [](const float* v) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "(%ld, %ld, %ld)", std::lround(v[0] * 255),
                        std::lround(v[1] * 255), std::lround(v[2] * 255));
          return std::string(buf);
        };
        fail("shade.colour", "shade: the final image (colour.png) at pixel (" + std::to_string(i) +
                                 ", " + std::to_string(j) + "): expected " + rgb(x) + ", got " +
                                 rgb(y));
        continue;
      }
      ++compared;
    }
  if (compared) ok("shade.colour");
}

}  // namespace pt::grade
