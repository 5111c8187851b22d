// Mutant 09 of the mutation test (issue 5): src/pipeline/depth.cpp with one classic bug planted,
// depth interpolated perspective-correctly "by mistake": zs is weighted by 1/ze along the
// span as E26 does for colours, though zs is already linear in screen space (E18) (BUG below).
// Everything else is the reference stage as it was when this copy was made; the grader must
// catch the bug at the depth stage with a one-line reason (tests/mutants/run.sh).
// Step 7: hidden surface removal with the z-buffer (E18, E19).
#include <algorithm>
#include <cstdio>

#include "pipeline/stages.h"

namespace pt {
namespace {

// E18: zs is linear in screen space, so interpolating it along the span is exact. Each pixel's
// depth is computed directly from the span's ends (no running sum), and kept between them.
struct SpanDepth {
  double xa, xb, za, zb, lo, hi, ia, ib;  // ia, ib: 1/ze at the ends, from E14 backwards
  SpanDepth(const Span& s, double D, double F)
      : xa(s.xa), xb(s.xb), za(s.za), zb(s.zb), lo(std::min(s.za, s.zb)), hi(std::max(s.za, s.zb)),
        ia((1 - s.za * (F - D) / F) / D), ib((1 - s.zb * (F - D) / F) / D) {}
  // BUG: E26's weighting applied to depth (the reference interpolates zs linearly, E18).
  double at(double xc) const {
    const double t = (xc - xa) / (xb - xa);
    return std::clamp(((1 - t) * za * ia + t * zb * ib) / ((1 - t) * ia + t * ib), lo, hi);
  }
};

// The value a z-buffer of the scene's format holds for depth z (E19): float32 rounds to the
// nearest float; unorm16 and unorm24 hold round(z (2^n - 1)), here as the float k / (2^n - 1),
// which keeps every level distinct and in order.
struct DepthQuantizer {
  double levels;  // 2^n - 1, or 0 for float32
  explicit DepthQuantizer(DepthFormat f)
      : levels(f == DepthFormat::Unorm16 ? 65535.0 : f == DepthFormat::Unorm24 ? 16777215.0 : 0.0) {}
  float operator()(double z) const {
    return levels == 0 ? float(z) : float(std::nearbyint(std::clamp(z, 0.0, 1.0) * levels) / levels);
  }
};

}  // namespace

DepthOut depth_stage(const Scene& scene, const Plan& plan, const ScreenOut& screen, const RasterOut& raster,
                     StageLog* log, DepthOut /*reuse*/) {
  DepthOut d;
  d.width = scene.width, d.height = scene.height;
  d.z.assign(size_t(d.width) * d.height, 1.0f);  // E19: start at the far plane
  d.owner.assign(d.z.size(), -1);
  const bool test = plan.depth_test;
  const DepthQuantizer quantize(scene.depth_format);
  double zlo = 1.0, zhi = 0.0;  // one grey scale for every snapshot, from all spans' ends
  if (log) {
    log->set("eq", test ? ojson::array({"E18", "E19"}) : ojson::array({"E18"}));
    log->set("depth_test", test);
    log->set("format", to_string(scene.depth_format));
    for (const Span& s : raster.spans) zlo = std::min({zlo, s.za, s.zb}), zhi = std::max({zhi, s.za, s.zb});
    log->set("grey_scale", {{"white", zlo}, {"dark", zhi}, {"black", "empty (z = 1)"}});
  }
  const int every = log ? log->filter().snapshot_every : 0;
  for (uint32_t k = 0; k < screen.size(); ++k) {
    const uint32_t id = screen.ids[k];
    const bool traced = log && log->polygon(id);
    uint32_t fragments = 0, kept = 0;
    const bool window = traced && log->filter().window.has_value();
    ojson frags;  // null (no allocation) unless a window is traced
    for (uint32_t si = raster.offsets[k]; si < raster.offsets[k + 1]; ++si) {
      const Span& s = raster.spans[si];
      float* Z = &d.z[size_t(s.y) * d.width];
      int32_t* owner = &d.owner[size_t(s.y) * d.width];
      const SpanDepth depth(s, scene.camera.D, scene.camera.F);
      for (int32_t i = s.first; i <= s.last; ++i) {
        const float z = quantize(depth.at(i + 0.5));
        // E19: strictly nearer wins, ties keep the first. Without the test, z < 1 still holds
        // back a polygon on the far plane, as the cleared buffer would.
        const bool keep = z < (test ? Z[i] : 1.0f);
        if (window && log->pixel(i, s.y))
          frags.push_back({{"pixel", {i, s.y}}, {"z", z}, {"Z_before", Z[i]}, {"kept", keep}});
        ++fragments;
        if (keep) Z[i] = z, owner[i] = int32_t(si), ++kept;
      }
    }
    if (!traced) continue;
    ojson rec = {{"polygon", id}, {"eq", test ? "E19" : "E18"}, {"fragments", fragments}, {"kept", kept}, {"rejected", fragments - kept}};
    if (window) {
      log->count(frags.size());
      rec["window_fragments"] = frags.is_null() ? ojson::array() : frags;
    }
    if (every > 0 && (k + 1) % every == 0 && k + 1 < screen.size()) {
      char name[40];
      std::snprintf(name, sizeof name, "after-polygon-%04u", id);
      rec["snapshot"] = log->depth_snapshot(name, d.width, d.height, d.z, zlo, zhi);
    }
    log->add(rec);
  }
  if (log) log->set("final", log->depth_snapshot("final", d.width, d.height, d.z, zlo, zhi));
  return d;
}

}  // namespace pt
