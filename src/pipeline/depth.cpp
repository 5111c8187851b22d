// Step 7: hidden surface removal with the z-buffer (E18, E19).
// A traced run fills a DepthWitness; records/depth.cpp turns it into the records.
#include <algorithm>

#include "base/wide_vectors.h"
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
  // std::clamp's rule, with both comparisons made every time, so that a loop of it has no branch
  // and vectorises
  double at(double xc) const {
    const double z = za + (xc - xa) * slope;
    const bool below = z < lo, above = hi < z;
    return below ? lo : above ? hi : z;
  }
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

// E19 along span si, untraced: test_span's comparisons with no branch in the loop, so that the
// compiler can vectorise it (each lane does one pixel's arithmetic exactly as test_span does).
// kFloat32: the buffer is float32, whose quantizer is a conversion.
template <bool kTest, bool kFloat32>
[[gnu::always_inline]] inline void test_span_untraced(const Span& s, uint32_t si,
                                                      const DepthQuantizer& quantize, DepthOut& d) {
  float* Z = &d.z[size_t(s.y) * d.width];
  int32_t* owner = &d.owner[size_t(s.y) * d.width];
  const SpanDepth depth(s);
  const int32_t last = s.last;  // read once: a store to owner[] might otherwise change it
  for (int32_t i = s.first; i <= last; ++i) {
    const double at = depth.at(i + 0.5);
    const float z = kFloat32 ? float(at) : quantize(at), was = Z[i];
    const bool keep = z < (kTest ? was : 1.0f);
    Z[i] = keep ? z : was;
    // keep ? si : owner[i] as a mask: the compiler makes the ternary a store under a branch
    const int32_t mask = -int32_t(keep);
    owner[i] = (owner[i] & ~mask) | (int32_t(si) & mask);
  }
}

// Untraced: E19 along every span, in draw order; a short span pixel by pixel (vector code would
// cost more than it saves), a long one in vectors.
template <bool kTest, bool kFloat32>
[[gnu::always_inline]] inline void test_spans(const RasterOut& raster,
                                              const DepthQuantizer& quantize, DepthOut& d) {
  constexpr int32_t kShort = 16;
  for (uint32_t si = 0; si < raster.spans.size(); ++si) {
    const Span& s = raster.spans[si];
    if (s.last - s.first < kShort)
      test_span(s, si, kTest, quantize, d, nullptr, nullptr);
    else
      test_span_untraced<kTest, kFloat32>(s, si, quantize, d);
  }
}

// The untraced run: one loop for each combination of the test and the format (float32: the
// quantizer is a conversion). On one thread: split by rows between two cores, each read every
// span, and the cache lines of the spans going between the cores cost more than the second core
// saved (README, "Speed").
PT_WIDE_VECTORS void test_all(const RasterOut& raster, bool test, const DepthQuantizer& quantize,
                              DepthOut& d) {
  const bool float32 = quantize.levels == 0;
  if (test)
    float32 ? test_spans<true, true>(raster, quantize, d)
            : test_spans<true, false>(raster, quantize, d);
  else
    float32 ? test_spans<false, true>(raster, quantize, d)
            : test_spans<false, false>(raster, quantize, d);
}

}  // namespace

DepthOut depth_stage(const Scene& scene, const Plan& plan, const ScreenOut& screen,
                     const RasterOut& raster, DepthWitness* witness, DepthOut d) {
  // tracing compiled out: the traced branches below go too
  if constexpr (!kTracing) witness = nullptr;
  d.width = scene.width, d.height = scene.height;
  const bool test = plan.depth_test;
  const DepthQuantizer quantize(scene.depth_format);
  d.z.assign(size_t(d.width) * d.height, 1.0f);  // E19: start at the far plane
  d.owner.assign(d.z.size(), -1);
  if (!witness) {
    test_all(raster, test, quantize, d);
    return d;
  }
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
