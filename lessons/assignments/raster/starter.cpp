// Assignment: scanline rasterization and the fill rule (E16, E17, E18, E20). Replace each TODO;
// keep the function's signature and what it puts in the witness (pipeline/witness.h): the
// trace's records are written from it and from the spans you return, and the grader compares
// them with the reference's, field by field. Build it in your kit,
// where this file is raster.cpp at the top: cmake -S . -B build && cmake --build build &&
// ./grade.sh run See lessons/assignments/raster/README.md for what is graded.
//
// As it is, this starter fills each polygon's bounding box with the depth and the attributes of
// its first corner: every polygon shows as a flat rectangle.
//
// Only the scene's default arithmetic, "exact", is graded: snap every corner to 1/256 pixel
// (given below), then decide every pixel in 64-bit integers from the snapped corners.
#include <algorithm>
#include <cmath>

#include "pipeline/stages.h"

namespace pt {
namespace {

constexpr int64_t kSub = 256;   // sub-pixel steps per pixel (8 bits)
constexpr int64_t kHalf = 128;  // a pixel centre, i + 1/2, in sub-pixel units

// ceil(a / b) for b > 0, in integers.
int64_t ceil_div(int64_t a, int64_t b) { return a >= 0 ? (a + b - 1) / b : -((-a) / b); }

struct Corner {
  int64_t x, y;  // snapped, in 1/256 pixel
  double z;      // zs (E14)
};

}  // namespace

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
// `witness` is null unless the run is traced: then each polygon the trace shows gets an entry,
// and each of its spans inside the trace's window.
RasterOut raster_stage(const Scene& scene, const ScreenOut& screen, RasterWitness* witness,
                       RasterOut /*reuse*/) {
  RasterOut out;
  out.layout = screen.layout;
  out.perspective = screen.layout.count > 0 && scene.interpolation == Interpolation::Perspective;
  // with E26, the values over w, then 1/w
  out.stride = screen.layout.count + (out.perspective ? 1 : 0);
  out.offsets.push_back(0);
  const int n = out.stride;
  std::vector<Corner> v;
  // per corner, n values: the attributes (divided by w and then 1/w for E26)
  std::vector<double> values;
  for (uint32_t k = 0; k < screen.size(); ++k) {
    const uint32_t id = screen.ids[k];
    v.clear(), values.clear();
    bool finite = true;
    for (uint32_t i : screen.corners(k)) {
      const ScreenVertex& s = screen.vertices[i];
      finite &= std::isfinite(s.x) && std::isfinite(s.y);
      // E17: snap to the nearest 1/256 pixel, ties to even (clamped near the image: clipping
      // keeps every corner inside up to rounding).
      auto snap = [](double p, double hi) {
        return int64_t(std::nearbyint(std::clamp(p, -1.0, hi + 1.0) * kSub));
      };
      v.push_back({finite ? snap(s.x, scene.width) : 0, finite ? snap(s.y, scene.height) : 0, s.z});
      const double* a = screen.attributes_of(i);
      const double scale = out.perspective ? s.inv_w : 1.0;  // E26: interpolate a/w and 1/w
      for (int c = 0; c < screen.layout.count; ++c) values.push_back(a[c] * scale);
      if (out.perspective) values.push_back(s.inv_w);
    }
    if (!finite) {
      out.offsets.push_back(uint32_t(out.spans.size()));
      continue;
    }
    // Twice the signed area, in 1/256 pixel squared (y down): positive is clockwise on screen.
    int64_t area2 = 0;
    for (size_t i = 0; i < v.size(); ++i)
      area2 += v[i].x * v[(i + 1) % v.size()].y - v[(i + 1) % v.size()].x * v[i].y;
    const bool traced = witness && witness->filter.polygon(id);
    if (traced) {
      RasterPolygon& p = witness->polygons.emplace_back(id);
      for (const Corner& c : v) p.snapped.push_back({c.x, c.y});
      p.snapped_area2 = area2;
    }
    // TODO (E16, E17): the polygon's edges (a horizontal one owns no scanline); on each scanline
    // j whose centre y = j + 1/2 an edge owns (y1 <= y < y2), its x by E16, exactly as the fraction
    // x_num / x_den; the span [xstart, xend) from the last left edge to the first right edge, and
    // its pixels: i with xstart <= i + 1/2 < xend (first .. last), inside the image.
    // TODO (E18): the depth zs at xstart and xend, interpolated along the two edges.
    // TODO (E20): the attributes at xstart and xend, interpolated along the two edges.
    // The starter fills the bounding box, with the first corner's depth and attributes.
    int64_t x0 = v[0].x, x1 = v[0].x, y0 = v[0].y, y1 = v[0].y;
    for (const Corner& c : v)
      x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y),
      y1 = std::max(y1, c.y);
    const int64_t j0 = std::max<int64_t>(0, ceil_div(y0 - kHalf, kSub)),
                  j1 = std::min<int64_t>(scene.height - 1, ceil_div(y1 - kHalf, kSub) - 1);
    for (int64_t j = j0; j <= j1; ++j) {
      const double xstart = double(x0) / kSub, xend = double(x1) / kSub;
      const int64_t first = std::max<int64_t>(0, ceil_div(x0 - kHalf, kSub)),
                    last = std::min<int64_t>(scene.width - 1, ceil_div(x1 - kHalf, kSub) - 1);
      if (first > last) continue;
      const Span s{k, int32_t(j), int32_t(first), int32_t(last), xstart, xend, v[0].z, v[0].z};
      out.spans.push_back(s);
      if (n) {  // the values at xstart, then at xend (E20), n of each
        out.attributes.insert(out.attributes.end(), values.begin(), values.begin() + n);
        out.attributes.insert(out.attributes.end(), values.begin(), values.begin() + n);
      }
      // TODO (E16): note the span's two edges, left then right, on this scanline: each a
      // RasterEdge {from (top corner), to (bottom corner), both in pixels; x; x_num, x_den}.
      // The starter notes none.
      if (traced && witness->filter.window_overlaps(s.first, s.last, s.y))
        witness->spans.push_back({id, uint32_t(out.spans.size() - 1), {}});
    }
    out.offsets.push_back(uint32_t(out.spans.size()));
  }
  return out;
}

}  // namespace pt
