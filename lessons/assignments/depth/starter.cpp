// Assignment: the z-buffer (E18, E19). Replace each TODO; keep the function's signature and what
// it puts in the witness (pipeline/witness.h): the trace's records are written from it, and the
// grader compares them with the reference's, field by field. Build it in your kit,
// where this file is depth.cpp at the top: cmake -S . -B build && cmake --build build && ./grade.sh
// run See lessons/assignments/depth/README.md for what is graded.
//
// As it is, this starter gives each span one depth (its left end's) and keeps every fragment,
// so whatever is drawn last is in front.
#include <algorithm>

#include "pipeline/stages.h"

namespace pt {
namespace {

// TODO (E18): the depth at the pixel centre xc of a span, from the depths za at xa and zb at xb
// (zs is linear in screen space, so linear interpolation is exact). Rounding can take a value a
// hair past the ends: keep it between za and zb. The starter gives every pixel the depth za.
struct SpanDepth {
  double xa, za, xb, zb;
  explicit SpanDepth(const Span& s) : xa(s.xa), za(s.za), xb(s.xb), zb(s.zb) {}
  double at(double xc) const {
    (void)xc;
    return za;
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

}  // namespace

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
// `witness` is null unless the run is traced: then each polygon the trace shows gets an entry.
DepthOut depth_stage(const Scene& scene, const Plan& plan, const ScreenOut& screen,
                     const RasterOut& raster, DepthWitness* witness, DepthOut /*reuse*/) {
  DepthOut d;
  d.width = scene.width, d.height = scene.height;
  d.z.assign(size_t(d.width) * d.height, 1.0f);  // E19: start at the far plane (given)
  d.owner.assign(d.z.size(), -1);
  const bool test = plan.depth_test;
  const DepthQuantizer quantize(scene.depth_format);
  for (uint32_t k = 0; k < screen.size(); ++k) {
    DepthPolygon p(screen.ids[k]);  // what the witness notes of this polygon
    const bool traced = witness && witness->filter.polygon(p.id);
    const bool window = traced && witness->filter.window.has_value();
    for (uint32_t si : raster.spans_of(k)) {
      const Span& s = raster.spans[si];
      float* Z = &d.z[size_t(s.y) * d.width];
      int32_t* owner = &d.owner[size_t(s.y) * d.width];
      const SpanDepth depth(s);
      for (int32_t i = s.first; i <= s.last; ++i) {
        const float z = quantize(depth.at(i + 0.5));
        // TODO (E19): keep the fragment iff z < Z[i] (strictly: on equal depth the polygon drawn
        // first wins); without the test (the plan's depth_test off), keep it iff z < 1. The
        // starter keeps every fragment: the polygon drawn last wins (the painter's algorithm).
        const bool keep = true;
        (void)test;
        if (window && witness->filter.pixel(i, s.y)) p.window.push_back({i, s.y, z, Z[i], keep});
        ++p.fragments;
        if (keep) Z[i] = z, owner[i] = int32_t(si), ++p.kept;
      }
    }
    if (!traced) continue;
    // a picture of the z-buffer (given)
    if (witness->after_polygon) p.snapshot = witness->after_polygon(k, d.z);
    witness->polygons.push_back(std::move(p));
  }
  return d;
}

}  // namespace pt
