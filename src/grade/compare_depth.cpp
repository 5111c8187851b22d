// The grader's comparison of the depth stage (E18, E19): its checks, record by record.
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

Comparer::Fragments Comparer::shade_fragments(const TraceFolder& f) {
  Fragments out;
  const Json* list = header(f, Stage::Shade, "window_fragments");
  for (const Json& fr : array_or_empty(list)) {
    auto p = as_int(field(&fr, "polygon"));
    auto q = as_pixel(field(&fr, "pixel"), W_, H_);
    if (p && q) out.emplace(std::make_tuple(*p, q->first, q->second), &fr);
  }
  return out;
}

void Comparer::depth() {
  const Json *R, *S;
  if (!load(Stage::Depth, R, S)) return;
  const Index sub = by_polygon(*S);
  const bool shade_both = traced(rman_, Stage::Shade) && traced(sman_, Stage::Shade);
  const Fragments rshown = shade_both ? shade_fragments(ref_) : Fragments{},
                  sshown = shade_both ? shade_fragments(sub_) : Fragments{};
  const Spans rspans = spans_of(records(ref_, rman_, Stage::Raster));
  each_polygon(
      Stage::Depth, *R, sub, "depth.buffer", true,
      [&](int64_t p, const Json& r, const Json& s, const std::string& at) {
        // Were all of this polygon's pixels still comparable before it? Then its counts must agree.
        bool clean = complete_;
        if (rspans.count(p))
          for (const auto& [y, span] : rspans.at(p)) {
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
          const std::string px =
              at + ", pixel (" + std::to_string(q->first) + ", " + std::to_string(q->second) + ")";
          auto g = sf.find(*q);
          if (g == sf.end()) {
            fail("depth.z", px + ": no fragment in the submission's 07-depth.json");
            set_bad_px(q->first, q->second), polygon_ok = false;
            continue;
          }
          const Json* span = nullptr;
          if (auto ps = rspans.find(p); ps != rspans.end())
            if (auto row = ps->second.find(q->second); row != ps->second.end()) span = row->second;
          if (!fragment(f, *g->second, px, span, as_str(field(&r, "eq")) == "E19")) {
            set_bad_px(q->first, q->second), polygon_ok = false;
            continue;
          }
        }
        if (clean && polygon_ok) {
          Diff d;
          if (differ_in(r, s, {"fragments", "kept", "rejected"}, geom_tol, d))
            fail("depth.buffer", at + ": " + d.text());
          else
            ok("depth.buffer");
        } else if (clean) {
          unreached({"depth.buffer"}, at);
        }
      },
      [&](int64_t, const Json& r) {  // its fragments' pixels are left out of later comparisons
        for (const Json& f : array_or_empty(field(&r, "window_fragments")))
          if (auto q = as_pixel(field(&f, "pixel"), W_, H_)) set_bad_px(q->first, q->second);
      });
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
        fail("depth.buffer",
             "depth: polygon " + std::to_string(p) + ", pixel (" + std::to_string(i) + ", " +
                 std::to_string(j) + "): expected this fragment " +
                 (shown ? "to be the one the pixel shows" : "to be hidden by a later one") +
                 ", but the shade stage was told otherwise (08-shade.json \"visible\")");
        set_bad_px(i, j);
      }
    }
  final_depth();
}

// One fragment (E18, E19); `span` is the reference's span it is on, `tested` whether the
// reference applied E19 to this polygon (not E18 alone).
bool Comparer::fragment(const Json& a, const Json& b, const std::string& px, const Json* span,
                        bool tested) {
  Diff d;
  if (differ_in(a, b, {"z"}, depth_tol, d)) {
    fail("depth.z",
         with_diagnosis(px + ": " + d.text() + " (E18: z interpolated linearly in screen space)",
                        depth_divergence(d, a, b, span)));
    unreached({"depth.test"}, px);
    return false;
  }
  ok("depth.z");
  const Json* za = field(&a, "Z_before");
  const Json* zb = field(&b, "Z_before");
  if (differ_in(a, b, {"Z_before"}, depth_tol, d)) {
    fail("depth.test", with_diagnosis(px + ": the z-buffer before this fragment: " +
                                          d.text().substr(d.text().find("expected")),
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
    fail("depth.test", with_diagnosis(px + ": z = " + z + " against Z = " + Z + ": expected " +
                                          (kept ? "kept" : "rejected") + ", got " +
                                          (kept ? "rejected" : "kept") + " (E19: kept iff z < Z)",
                                      v));
    return false;
  }
  ok("depth.test");
  return true;
}

// depth.z's diagnosis also reads the span's ends, E10's P (for 1/ze, E14 undone) and the buffer's
// format.
Divergence Comparer::depth_divergence(const Diff& d, const Json& a, const Json& b,
                                      const Json* span) {
  Divergence v = divergence("depth.z", d, &a, &b);
  v.span = span;
  v.depth_format = as_str(header(ref_, Stage::Depth, "format"));
  const Json* P = header(ref_, Stage::Clip, "P");
  if (P && P->is_array() && P->size() == 4 && numeric_array((*P)[2]) && numeric_array((*P)[3]) &&
      (*P)[2].size() == 4 && (*P)[3].size() == 4 && (*P)[2][2].get<double>() != 0)
    v.far_ratio = (*P)[3][2].get<double>() / (*P)[2][2].get<double>();
  return v;
}

void Comparer::final_depth() {
  Image a, b;
  if (!final_images("depth.exr", "depth.buffer", "depth", a, b)) return;
  size_t compared = 0;
  for (int j = 0; j < H_; ++j)
    for (int i = 0; i < W_; ++i) {
      if (bad_px(i, j)) continue;
      const float za = a.pixels[(size_t(j) * W_ + i) * 3], zb = b.pixels[(size_t(j) * W_ + i) * 3];
      if (!close(za, zb, in_force(kDepthId))) {
        fail("depth.buffer", "depth: the final z-buffer (depth.exr) at pixel (" +
                                 std::to_string(i) + ", " + std::to_string(j) + "): expected " +
                                 show_pair(Json(double(za)), Json(double(zb))).first + ", got " +
                                 show_pair(Json(double(za)), Json(double(zb))).second);
        set_bad_px(i, j);
        continue;
      }
      ++compared;
    }
  if (compared) ok("depth.buffer");
}

}  // namespace pt::grade
