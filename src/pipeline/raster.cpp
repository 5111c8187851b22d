// Step 6: scan conversion into x-spans (E16, E17).
//
// Arithmetic: every vertex is first snapped to 1/256 of a pixel (E17, ties to even), and
// every coverage decision is then made exactly in 64-bit integers. An edge's x on a scanline
// is the fraction N / (256 dy) computed afresh for each scanline, never by adding increments,
// so two polygons that share an edge see exactly the same x and the top-left rule decides
// every tie the same way for both: a shared edge is drawn exactly once.
#include <algorithm>
#include <cmath>

#include "pipeline/stages.h"

namespace pt {
namespace {

constexpr int64_t kSub = 256;   // sub-pixel steps per pixel (8 bits)
constexpr int64_t kHalf = 128;  // a pixel centre, i + 1/2, in sub-pixel units

int64_t ceil_div(int64_t a, int64_t b) {  // b > 0
  return a >= 0 ? (a + b - 1) / b : -((-a) / b);
}

struct Snapped {
  int64_t x, y;
  double z;
};

// An edge of a polygon, top (smaller y) to bottom, owning scanline centres y0 <= Y < y1.
struct Edge {
  Snapped top, bottom;
  bool left;  // the span starts at a left edge and ends at a right edge
  // x at scanline centre Y, as the fraction num / den in sub-pixel units (E16)
  int64_t num(int64_t Y) const { return top.x * den() + (Y - top.y) * (bottom.x - top.x); }
  int64_t den() const { return bottom.y - top.y; }
  double z(int64_t Y) const { return top.z + double(Y - top.y) / double(den()) * (bottom.z - top.z); }
};

ojson edge_json(const Edge& e, int64_t Y) {
  return {{"from", {double(e.top.x) / kSub, double(e.top.y) / kSub}},
          {"to", {double(e.bottom.x) / kSub, double(e.bottom.y) / kSub}},
          {"x", double(e.num(Y)) / double(e.den() * kSub)},
          {"x_num", e.num(Y)}, {"x_den", e.den() * kSub}};
}

}  // namespace

RasterOut raster_stage(const Scene& scene, const ScreenOut& screen, StageLog* log) {
  const int W = scene.width, H = scene.height;
  RasterOut out;
  out.offsets.push_back(0);
  std::vector<Snapped> v;
  std::vector<Edge> edges;
  ojson polys = ojson::array();
  for (uint32_t k = 0; k < screen.size(); ++k) {
    const uint32_t id = screen.ids[k];
    const bool traced = log && log->polygon(id);
    v.clear();
    for (uint32_t i = screen.offsets[k]; i < screen.offsets[k + 1]; ++i) {
      const ScreenVertex& s = screen.vertices[i];
      // Clipping keeps 0 <= x <= W, 0 <= y <= H up to rounding; the clamp only guards it.
      double x = std::clamp(s.x, -1.0, W + 1.0), y = std::clamp(s.y, -1.0, H + 1.0);
      v.push_back({int64_t(std::nearbyint(x * kSub)), int64_t(std::nearbyint(y * kSub)), s.z});
    }
    // Twice the signed area in pixel coordinates (y down): positive means clockwise on screen.
    int64_t area2 = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      const Snapped &a = v[i], &b = v[(i + 1) % v.size()];
      area2 += a.x * b.y - b.x * a.y;
    }
    edges.clear();
    int64_t ymin = INT64_MAX, ymax = INT64_MIN;
    for (size_t i = 0; i < v.size() && area2 != 0; ++i) {
      const Snapped &a = v[i], &b = v[(i + 1) % v.size()];
      if (a.y == b.y) continue;  // a horizontal edge owns no scanline
      bool down = b.y > a.y;
      // Clockwise on screen: edges going down bound the span on the right.
      edges.push_back({down ? a : b, down ? b : a, (down != (area2 > 0))});
      ymin = std::min({ymin, a.y, b.y}), ymax = std::max({ymax, a.y, b.y});
    }
    if (traced) {
      ojson snapped = ojson::array();
      for (const Snapped& s : v) snapped.push_back({s.x, s.y});
      polys.push_back({{"polygon", id}, {"eq", "E17"}, {"snapped", snapped}, {"area2", area2},
                       {"winding", area2 > 0 ? "cw" : area2 < 0 ? "ccw" : "zero area"}});
    }
    if (!edges.empty()) {
      // Scanline j is at Y = 256 j + 128; the polygon owns ymin <= Y < ymax.
      int64_t j0 = std::max<int64_t>(0, ceil_div(ymin - kHalf, kSub));
      int64_t j1 = std::min<int64_t>(H - 1, ceil_div(ymax - kHalf, kSub) - 1);
      for (int64_t j = j0; j <= j1; ++j) {
        const int64_t Y = j * kSub + kHalf;
        int64_t first = INT64_MIN, last = INT64_MAX;
        const Edge *le = nullptr, *re = nullptr;
        for (const Edge& e : edges) {
          if (Y < e.top.y || Y >= e.bottom.y) continue;
          // Pixel i is covered iff xstart <= 256 i + 128 < xend (E17).
          int64_t i = ceil_div(e.num(Y) - kHalf * e.den(), kSub * e.den());
          if (e.left && i > first) first = i, le = &e;
          if (!e.left && i - 1 < last) last = i - 1, re = &e;
        }
        if (!le || !re) continue;
        first = std::max<int64_t>(first, 0), last = std::min<int64_t>(last, W - 1);
        if (first > last) continue;
        const double xa = double(le->num(Y)) / double(le->den() * kSub);
        const double xb = double(re->num(Y)) / double(re->den() * kSub);
        Span s{k, int32_t(j), int32_t(first), int32_t(last), xa, xb, le->z(Y), re->z(Y)};
        out.spans.push_back(s);
        if (traced && log->window_overlaps(s.first, s.last, s.y))
          log->add({{"polygon", id}, {"scanline", j}, {"y", double(j) + 0.5}, {"eq", "E16"},
                    {"edges", {edge_json(*le, Y), edge_json(*re, Y)}}, {"xstart", xa}, {"xend", xb},
                    {"first", s.first}, {"last", s.last}, {"fill", "E17"}, {"z", {s.za, s.zb}}, {"eq_z", "E18"}});
      }
    }
    out.offsets.push_back(uint32_t(out.spans.size()));
  }
  if (log) {
    log->set("eq", ojson::array({"E16", "E17"}));
    log->set("arithmetic", {{"mode", "exact"}, {"subpixel_bits", 8}, {"snap", "nearest 1/256 pixel, ties to even"},
                            {"coverage", "64-bit integers: pixel i in span iff xstart <= i + 1/2 < xend"}});
    log->set("polygons", polys);
  }
  return out;
}

}  // namespace pt
