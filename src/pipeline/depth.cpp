// Step 7: hidden surface removal with the z-buffer (E18, E19).
// A traced run fills a DepthWitness; records/depth.cpp turns it into the records.
#include <algorithm>

#include "base/parallel.h"
#include "pipeline/stages.h"

namespace pt {
namespace {

// E18: zs is linear in screen space, so interpolating it along the span is exact. Each pixel's
// depth is computed directly from the span's ends (no running sum), and kept between them.
struct SpanDepth {
  double xa, za, slope, lo, hi;
  explicit SpanDepth(const Span& s)
      : xa(s.xa),
        za(s.za),
        slope((s.zb - s.za) / (s.xb - s.xa)),
        lo(std::min(s.za, s.zb)),
        hi(std::max(s.za, s.zb)) {}
  double at(double xc) const { return std::clamp(za + (xc - xa) * slope, lo, hi); }
};

// The value a z-buffer of the scene's format holds for depth z (E19): float32 rounds to the
// nearest float; unorm16 and unorm24 hold round(z (2^n - 1)), here as the float k / (2^n - 1),
// which keeps every level distinct and in order.
struct DepthQuantizer {
  double levels;  // 2^n - 1, or 0 for float32
  explicit DepthQuantizer(DepthFormat f)
      : levels(f == DepthFormat::Unorm16   ? 65535.0
               : f == DepthFormat::Unorm24 ? 16777215.0
                                           : 0.0) {}
  float operator()(double z) const {
    return levels == 0 ? float(z)
                       : float(std::nearbyint(std::clamp(z, 0.0, 1.0) * levels) / levels);
  }
};

// E19 along span si: each pixel's fragment against the z-buffer. With `frags`, the fragments
// inside the filter's window are listed there. Returns how many fragments were kept.
// Inlined by force into both loops, traced and untraced (see cull.cpp's facing).
[[gnu::always_inline]] inline uint32_t test_span(const Span& s, uint32_t si, bool test,
                                                 const DepthQuantizer& quantize, DepthOut& d,
                                                 const TraceFilter* filter,
                                                 std::vector<DepthFragment>* frags) {
  float* Z = &d.z[size_t(s.y) * d.width];
  int32_t* owner = &d.owner[size_t(s.y) * d.width];
  const SpanDepth depth(s);
  uint32_t kept = 0;
  for (int32_t i = s.first; i <= s.last; ++i) {
    const float z = quantize(depth.at(i + 0.5));
    // E19: strictly nearer wins, ties keep the first. Without the test, z < 1 still holds
    // back a polygon on the far plane, as the cleared buffer would.
    const bool keep = z < (test ? Z[i] : 1.0f);
    if (frags && filter->pixel(i, s.y)) frags->push_back({i, s.y, z, Z[i], keep});
    if (keep) Z[i] = z, owner[i] = int32_t(si), ++kept;
  }
  return kept;
}

// Untraced: each thread clears its own rows (E19: to the far plane) and tests the spans on
// them, in draw order, so every pixel sees the same fragments in the same order as on one thread.
void test_all(const RasterOut& raster, bool test, const DepthQuantizer& quantize, DepthOut& d) {
  for_row_bands(d.height, false, [&](RowBand band) {
    for (int y = 0; y < d.height; ++y)
      if (band.owns(y)) {
        std::fill_n(&d.z[size_t(y) * d.width], d.width, 1.0f);
        std::fill_n(&d.owner[size_t(y) * d.width], d.width, -1);
      }
    for (uint32_t si = 0; si < raster.spans.size(); ++si)
      if (band.owns(raster.spans[si].y))
        test_span(raster.spans[si], si, test, quantize, d, nullptr, nullptr);
  });
}

}  // namespace

DepthOut depth_stage(const Scene& scene, const Plan& plan, const ScreenOut& screen,
                     const RasterOut& raster, DepthWitness* witness, DepthOut d) {
  // tracing compiled out: the traced branches below go too
  if constexpr (!kTracing) witness = nullptr;
  d.width = scene.width, d.height = scene.height;
  const bool test = plan.depth_test;
  const DepthQuantizer quantize(scene.depth_format);
  if (!witness) {
    d.z.resize(size_t(d.width) * d.height), d.owner.resize(d.z.size());
    test_all(raster, test, quantize, d);
    return d;
  }
  d.z.assign(size_t(d.width) * d.height, 1.0f);  // E19: start at the far plane
  d.owner.assign(d.z.size(), -1);
  const TraceFilter& f = witness->filter;
  for (uint32_t k = 0; k < screen.size(); ++k) {
    DepthPolygon p(screen.ids[k]);
    const bool traced = f.polygon(p.id), window = traced && f.window.has_value();
    for (uint32_t si : raster.spans_of(k)) {
      const Span& s = raster.spans[si];
      p.fragments += uint32_t(s.last - s.first + 1);
      p.kept += test_span(s, si, test, quantize, d, &f, window ? &p.window : nullptr);
    }
    if (!traced) continue;
    if (witness->after_polygon) p.snapshot = witness->after_polygon(k, d.z);
    witness->polygons.push_back(std::move(p));
  }
  return d;
}

}  // namespace pt
