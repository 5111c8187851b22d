// Step 6: scan conversion into x-spans (E16, E17), in the scene's arithmetic.
//
// exact (the default): every vertex is first snapped to 1/256 of a pixel (E17, ties to even),
// and every coverage decision is then made exactly in 64-bit integers. An edge's x on a
// scanline is the fraction N / (256 dy) computed afresh for each scanline, never by adding
// increments, so two polygons that share an edge see exactly the same x and the top-left rule
// decides every tie the same way for both: a shared edge is drawn exactly once.
//
// float, double: the lecture's incremental form on the unsnapped vertices: x starts at the
// edge's first scanline and x += dx/dy on each next one, in that precision. Rounding builds up
// along long edges, and ties on pixel centres fall either way: the hard cases show where.
//
// A traced run fills a RasterWitness; records/raster.cpp turns it into the records.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "base/parallel.h"
#include "pipeline/stages.h"

namespace pt {
namespace {

constexpr int64_t kSub = 256;   // sub-pixel steps per pixel (8 bits)
constexpr int64_t kHalf = 128;  // a pixel centre, i + 1/2, in sub-pixel units

int64_t ceil_div(int64_t a, int64_t b) {  // b > 0
  return a >= 0 ? (a + b - 1) / b : -((-a) / b);
}
int64_t floor_div(int64_t a, int64_t b) { return -ceil_div(-a, b); }  // b > 0

// A polygon's edges, ready to give each scanline its span. Both kinds of arithmetic share the
// scanline loop below and differ only in how an edge finds its x.
struct ExactEdge {
  int64_t tx, ty, bx, by;  // top and bottom, in 1/256 pixel
  double tz, bz;
  bool left;        // the span starts at a left edge and ends at a right edge
  int64_t j0, j1;   // the scanlines it owns: centres ty <= 256 j + 128 < by
  int64_t num = 0;  // x at the current scanline is num / den (E16), in 1/256 pixel
  const double *ta = nullptr, *ba = nullptr;  // the attributes at top and bottom
  int64_t den() const { return by - ty; }

  void at(int64_t j) { num = tx * den() + (j * kSub + kHalf - ty) * (bx - tx); }
  // The first pixel whose centre is at or right of x, 256 i + 128 >= num / den (E17).
  int64_t first_pixel_at_or_right() const { return ceil_div(num - kHalf * den(), kSub * den()); }
  double x() const { return double(num) / double(den() * kSub); }
  double z(int64_t j) const {
    return tz + double(j * kSub + kHalf - ty) / double(den()) * (bz - tz);
  }
  // E20 as the lecture writes it, Ia = [I1 (ys - y2) + I2 (y1 - ys)] / (y1 - y2), 1 the top.
  void values(int64_t j, int n, double* out) const {
    const double ys = double(j * kSub + kHalf), y1 = double(ty), y2 = double(by);
    for (int k = 0; k < n; ++k) out[k] = (ta[k] * (ys - y2) + ba[k] * (y1 - ys)) / (y1 - y2);
  }
  RasterEdge note() const {
    return {{double(tx) / kSub, double(ty) / kSub},
            {double(bx) / kSub, double(by) / kSub},
            x(),
            num,
            den() * kSub};
  }
};

template <class T>
struct StepEdge {
  T tx, ty, bx, by, tz, bz;
  bool left;
  int64_t j0, j1;
  T dxdy, dzdy, xj, zj;  // the running x and z (E16 by increments)
  const double *ta = nullptr, *ba = nullptr;

  void at(int64_t j) {
    if (j == j0) {
      xj = tx + (T(j) + T(0.5) - ty) * dxdy;
      zj = tz + (T(j) + T(0.5) - ty) * dzdy;
    } else {
      xj += dxdy, zj += dzdy;
    }
  }
  int64_t first_pixel_at_or_right() const { return int64_t(std::ceil(xj - T(0.5))); }
  double x() const { return double(xj); }
  double z(int64_t) const { return double(zj); }
  void values(int64_t j, int n, double* out) const {  // E20, in double whatever T is
    const double ys = double(j) + 0.5, y1 = double(ty), y2 = double(by);
    for (int k = 0; k < n; ++k) out[k] = (ta[k] * (ys - y2) + ba[k] * (y1 - ys)) / (y1 - y2);
  }
  RasterEdge note() const { return {{double(tx), double(ty)}, {double(bx), double(by)}, x()}; }
};

template <class N>
struct Corner {
  N x, y;
  double z;
  uint32_t i;  // which corner of the polygon: its attributes are values[i * stride ...]
};

// Twice the signed area in pixel coordinates (y down): positive means clockwise on screen.
template <class N>
N area2(const std::vector<Corner<N>>& v) {
  N a = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const size_t next = i + 1 < v.size() ? i + 1 : 0;
    a += v[i].x * v[next].y - v[next].x * v[i].y;
  }
  return a;
}

// Clipping keeps 0 <= x <= W, 0 <= y <= H up to rounding; the clamp only guards it.
double guard(double v, double hi) { return std::clamp(v, -1.0, hi + 1.0); }

// The two arithmetics: how a pixel coordinate becomes a number, and how an edge is made.
struct ExactMode {
  using N = int64_t;
  using Edge = ExactEdge;
  static N coord(double p) { return int64_t(std::nearbyint(p * kSub)); }  // ties to even
  static void note(const std::vector<Corner<N>>& v, N a2, RasterPolygon& p) {
    for (const Corner<N>& c : v) p.snapped.push_back({c.x, c.y});
    p.snapped_area2 = a2;
  }
  static Edge edge(const Corner<N>& t, const Corner<N>& u, bool left) {
    return {t.x,
            t.y,
            u.x,
            u.y,
            t.z,
            u.z,
            left,
            ceil_div(t.y - kHalf, kSub),
            ceil_div(u.y - kHalf, kSub) - 1};
  }
};

template <class T>
struct StepMode {
  using N = T;
  using Edge = StepEdge<T>;
  static N coord(double p) { return T(p); }
  static void note(const std::vector<Corner<N>>& v, N a2, RasterPolygon& p) {
    for (const Corner<N>& c : v) p.vertices.push_back({double(c.x), double(c.y)});
    p.area2 = double(a2);
  }
  static Edge edge(const Corner<N>& t, const Corner<N>& u, bool left) {
    const T dy = u.y - t.y;
    return {t.x,
            t.y,
            u.x,
            u.y,
            T(t.z),
            T(u.z),
            left,
            int64_t(std::ceil(t.y - T(0.5))),
            int64_t(std::ceil(u.y - T(0.5))) - 1,
            (u.x - t.x) / dy,
            (T(u.z) - T(t.z)) / dy,
            0,
            0,
            nullptr,
            nullptr};
  }
};

// Where the scanline loop puts its spans: at the end of `out` (one thread), nowhere but in a
// count (a split's first pass: how many spans each range makes), or into room already made in
// `out` from span `next` on (the split's second pass, each range after the ones before it).
struct SpanSink {
  enum Mode { Append, Count, Place } mode;
  RasterOut& out;
  size_t next = 0;  // the index the next span gets

  // Span s stored at index next; returns where its 2 * stride values go (nullptr: nowhere).
  double* put(const Span& s) {
    const size_t n = 2 * size_t(out.stride), at = next++;
    if (mode == Count) return nullptr;
    if (mode == Append) out.spans.push_back(s), out.attributes.resize(out.attributes.size() + n);
    if (mode == Place) out.spans[at] = s;
    return out.attributes.data() + at * n;
  }
};

// The scanline loop (E16, E17): on each row, the last left edge and the first right edge.
template <class Edge>
void spans(std::vector<Edge>& edges, uint32_t k, uint32_t id, int W, int H, SpanSink& sink,
           RasterWitness* witness) {
  if (edges.empty()) return;
  int64_t j0 = INT64_MAX, j1 = INT64_MIN;
  for (const Edge& e : edges) j0 = std::min(j0, e.j0), j1 = std::max(j1, e.j1);
  const bool traced = witness && witness->filter.polygon(id);
  for (int64_t j = j0; j <= j1; ++j) {
    int64_t first = INT64_MIN, last = INT64_MAX;
    const Edge *le = nullptr, *re = nullptr;
    for (Edge& e : edges) {
      if (j < e.j0 || j > e.j1) continue;
      e.at(j);
      const int64_t i = e.first_pixel_at_or_right();
      if (e.left && i > first) first = i, le = &e;
      if (!e.left && i - 1 < last) last = i - 1, re = &e;  // centres strictly left of x
    }
    if (!le || !re || j < 0 || j >= H) continue;
    first = std::max<int64_t>(first, 0), last = std::min<int64_t>(last, W - 1);
    if (first > last) continue;
    const Span s{k,       int32_t(j), int32_t(first), int32_t(last),
                 le->x(), re->x(),    le->z(j),       re->z(j)};
    // the values at each span end, written in place (a copy's memmove cost more)
    if (double* v = sink.put(s); v && sink.out.stride)
      le->values(j, sink.out.stride, v), re->values(j, sink.out.stride, v + sink.out.stride);
    if (traced && witness->filter.window_overlaps(s.first, s.last, s.y))
      witness->spans.push_back({id, uint32_t(sink.next - 1), {le->note(), re->note()}});
  }
}

// Rasterizes polygon after polygon, reusing its buffers (no allocation per polygon or span).
template <class Mode>
class Rasterizer {
 public:
  Rasterizer(const Scene& scene, SpanSink& sink, RasterWitness* witness)
      : scene_(scene), sink_(sink), out_(sink.out), witness_(witness) {}

  void polygon(const ScreenOut& screen, uint32_t k) {
    v_.clear();
    for (uint32_t i : screen.corners(k)) {
      const ScreenVertex& s = screen.vertices[i];
      // the loader refuses overflow; never convert NaN
      if (!std::isfinite(s.x) || !std::isfinite(s.y)) return;
      v_.push_back({Mode::coord(guard(s.x, scene_.width)), Mode::coord(guard(s.y, scene_.height)),
                    s.z, uint32_t(v_.size())});
    }
    const typename Mode::N a2 = area2(v_);
    if (witness_ && witness_->filter.polygon(screen.ids[k]))
      Mode::note(v_, a2, witness_->polygons.emplace_back(screen.ids[k]));
    edges_.clear();
    if (a2 == 0 || !holds_a_centre()) return;  // no span can start: skip making its edges
    // counting spans needs no values
    const bool values = out_.stride > 0 && sink_.mode != SpanSink::Count;
    if (values) corner_values(screen, k);
    for (size_t i = 0; i < v_.size() && a2 != 0; ++i) {
      const auto &a = v_[i], &b = v_[i + 1 < v_.size() ? i + 1 : 0];
      if (a.y == b.y) continue;  // a horizontal edge owns no scanline
      const bool down = b.y > a.y;
      // Clockwise on screen, edges going down bound the span on the right.
      edges_.push_back(Mode::edge(down ? a : b, down ? b : a, down != (a2 > 0)));
      if (values) {
        edges_.back().ta = &values_[(down ? a : b).i * out_.stride];
        edges_.back().ba = &values_[(down ? b : a).i * out_.stride];
      }
    }
    spans(edges_, k, screen.ids[k], scene_.width, scene_.height, sink_, witness_);
  }

 private:
  // The values the span ends interpolate, corner after corner (E20). E26: a/w and 1/w, to be
  // divided per pixel; affine: a itself.
  void corner_values(const ScreenOut& screen, uint32_t k) {
    values_.clear();
    for (uint32_t i : screen.corners(k)) {
      // none when count is 0
      const double* a = screen.attributes_of(i);
      const double scale = out_.perspective ? screen.vertices[i].inv_w : 1.0;
      for (int c = 0; c < screen.layout.count; ++c) values_.push_back(a[c] * scale);
      if (out_.perspective) values_.push_back(screen.vertices[i].inv_w);
    }
  }

  // Whether a pixel centre, (256 i + 128, 256 j + 128) in sub-pixels, lies in the box around
  // the corners: a pixel is drawn only if its centre is inside the polygon (E17), so one
  // without is skipped. Most triangles of a finely tessellated surface hold no centre. Exact
  // arithmetic only: the float modes' edges may round outside their own corners' box.
  bool holds_a_centre() const {
    if constexpr (!std::is_same_v<Mode, ExactMode>) {
      return true;
    } else {
      if (v_.empty()) return false;
      int64_t x0 = INT64_MAX, x1 = INT64_MIN, y0 = INT64_MAX, y1 = INT64_MIN;
      for (const auto& c : v_)
        x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y),
        y1 = std::max(y1, c.y);
      return ceil_div(x0 - kHalf, kSub) <= floor_div(x1 - kHalf, kSub) &&
             ceil_div(y0 - kHalf, kSub) <= floor_div(y1 - kHalf, kSub);
    }
  }

  const Scene& scene_;
  SpanSink& sink_;
  const RasterOut& out_;  // the layout of the values: stride, perspective
  RasterWitness* witness_;
  std::vector<Corner<typename Mode::N>> v_;
  std::vector<typename Mode::Edge> edges_;
  std::vector<double> values_;  // per corner, out_.stride values
};

// Polygons [b, e) of the screen list into `sink`; out.offsets[k + 1] gets the end of polygon k's
// spans (not when only counting).
template <class Mode>
void raster_range(const Scene& scene, const ScreenOut& screen, size_t b, size_t e, SpanSink& sink,
                  RasterWitness* witness) {
  Rasterizer<Mode> r(scene, sink, witness);
  for (uint32_t k = uint32_t(b); k < e; ++k) {
    r.polygon(screen, k);
    if (sink.mode != SpanSink::Count) sink.out.offsets[k + 1] = uint32_t(sink.next);
  }
}

// An empty output, laid out for this screen list's attributes.
void start(const Scene& scene, const ScreenOut& screen, RasterOut& out) {
  out.clear();
  out.layout = screen.layout;
  out.perspective = screen.layout.count > 0 && scene.interpolation == Interpolation::Perspective;
  out.stride = screen.layout.count + (out.perspective ? 1 : 0);
  out.offsets.assign(screen.size() + 1, 0);
}

// Polygons are independent until the z-buffer. One thread (and a traced run, so that the
// witness's span indices are those of `out`) appends polygon after polygon, with room for one
// span per polygon made first: a fine mesh has fewer spans than polygons, growing a vector by
// doubling to that size left each smaller buffer it outgrew resident (about 40 MB at 1M
// triangles), and room never written costs no memory. Several threads split the list into
// ranges and go over it twice: each counts its range's spans, then, with room made for all of
// them, writes its own from the count of the ranges before it on. The spans come out exactly as
// one thread makes them, and no range is made in a buffer of its own and copied in after (which
// held a second copy of half the spans at the peak, 16-34 MB at 1M triangles).
template <class Mode>
void raster_all(const Scene& scene, const ScreenOut& screen, RasterOut& out,
                RasterWitness* witness) {
  const Split parts = split(screen.size(), 2048, witness != nullptr);
  if (parts.parts == 1) {
    out.spans.reserve(screen.size());
    out.attributes.reserve(screen.size() * 2 * size_t(out.stride));
    SpanSink all{SpanSink::Append, out};
    return raster_range<Mode>(scene, screen, 0, screen.size(), all, witness);
  }
  std::vector<size_t> first(size_t(parts.parts) + 1);  // first[k]: range k's first span
  run_parts(parts, [&](int k, size_t b, size_t e) {
    SpanSink count{SpanSink::Count, out};
    raster_range<Mode>(scene, screen, b, e, count, nullptr);
    first[k + 1] = count.next;
  });
  for (int k = 0; k < parts.parts; ++k) first[k + 1] += first[k];
  out.spans.resize(first[parts.parts]);
  out.attributes.resize(first[parts.parts] * 2 * size_t(out.stride));
  run_parts(parts, [&](int k, size_t b, size_t e) {
    SpanSink place{SpanSink::Place, out, first[k]};
    raster_range<Mode>(scene, screen, b, e, place, nullptr);
  });
}

}  // namespace

RasterOut raster_stage(const Scene& scene, const ScreenOut& screen, RasterWitness* witness,
                       RasterOut out) {
  // tracing compiled out: the traced branches below go too
  if constexpr (!kTracing) witness = nullptr;
  start(scene, screen, out);
  switch (scene.arithmetic) {
    case Arithmetic::Exact: raster_all<ExactMode>(scene, screen, out, witness); break;
    case Arithmetic::Float: raster_all<StepMode<float>>(scene, screen, out, witness); break;
    case Arithmetic::Double: raster_all<StepMode<double>>(scene, screen, out, witness); break;
  }
  return out;
}

}  // namespace pt
