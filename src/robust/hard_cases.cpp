// The hard-case suite. Every case builds its geometry, runs the stages it needs in the
// arithmetic asked for, and compares what they produce with a reference that shares no code
// with them:
//   - coverage is counted per pixel from the raster stage's spans (Coverage) and compared with
//     a point-in-polygon test at pixel centres (CentreTest): E17's rule as a crossing count, in
//     int64 on the snapped vertices for exact, in long double on the given vertices otherwise;
//   - whole-pipeline cases clip and project once more, in long double and in eye space.
// One function per case; the table of cases at the bottom gives each its id and property.
#include "robust/hard_cases.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "pipeline/stages.h"
#include "plan/plan.h"
#include "run/pipeline.h"
#include "scene/load.h"

namespace pt {

// ---- The shared checkers ---------------------------------------------------------------------

namespace {

int64_t floor_div(int64_t a, int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

CentreTest::CentreTest(const std::vector<Outline>& outlines, Arithmetic arithmetic)
    : exact_(arithmetic == Arithmetic::Exact) {
  long double lo_x = 1e30L, hi_x = -1e30L, lo_y = 1e30L, hi_y = -1e30L;
  for (const Outline& o : outlines) {
    for (size_t k = 0; k < o.size(); ++k) {
      PixelPoint a = o[k], b = o[(k + 1) % o.size()];
      if (exact_) {  // E17's snap: nearest 1/256 pixel, ties to even (the default rounding mode)
        a = {std::nearbyint(a.x * 256), std::nearbyint(a.y * 256)};
        b = {std::nearbyint(b.x * 256), std::nearbyint(b.y * 256)};
      }
      lo_x = std::min({lo_x, a.x}), hi_x = std::max({hi_x, a.x});
      lo_y = std::min({lo_y, a.y}), hi_y = std::max({hi_y, a.y});
      if (a.y == b.y) continue;  // a horizontal edge owns no scanline
      if (a.y > b.y) std::swap(a, b);
      edges_.push_back({a.x, a.y, b.x, b.y});
      if (exact_)
        for (long double v : {a.x, a.y, b.x, b.y}) snapped_.push_back(int64_t(v));
    }
  }
  if (edges_.empty()) return;
  const long double unit = exact_ ? 256 : 1;
  i0_ = int(std::floor(lo_x / unit)) - 1, i1_ = int(std::ceil(hi_x / unit)) + 1;
  j0_ = int(std::floor(lo_y / unit)) - 1, j1_ = int(std::ceil(hi_y / unit)) + 1;
}

bool CentreTest::inside(int i, int j) const {
  if (i < i0_ || i > i1_ || j < j0_ || j > j1_) return false;
  bool in = false;
  if (exact_) {
    const int64_t cx = 256 * int64_t(i) + 128, cy = 256 * int64_t(j) + 128;
    for (size_t e = 0; e < edges_.size(); ++e) {
      const int64_t* s = &snapped_[4 * e];  // x1, y1, x2, y2 with y1 < y2
      if (cy < s[1] || cy >= s[3]) continue;
      // The edge's x at cy is <= cx, cross-multiplied by y2 - y1 > 0: exact in int64.
      if ((cx - s[0]) * (s[3] - s[1]) >= (cy - s[1]) * (s[2] - s[0])) in = !in;
    }
    return in;
  }
  const long double cx = i + 0.5L, cy = j + 0.5L;
  for (const Edge& e : edges_) {
    if (cy < e.y1 || cy >= e.y2) continue;
    if ((cx - e.x1) * (e.y2 - e.y1) >= (cy - e.y1) * (e.x2 - e.x1)) in = !in;
  }
  return in;
}

void Coverage::add_span(int y, int first, int last) {
  for (int i = first; i <= last; ++i) ++n_[size_t(y) * w_ + i];
}

void Coverage::add(const RasterOut& raster, uint32_t first, uint32_t last) {
  last = std::min<uint32_t>(last, uint32_t(raster.offsets.size() - 1));
  for (uint32_t k = first; k < last; ++k)
    for (uint32_t s : raster.spans_of(k)) {
      const Span& sp = raster.spans[s];
      add_span(sp.y, sp.first, sp.last);
    }
}

std::string CoverageCheck::text() const {
  return std::to_string(inside) + " centres inside: " + std::to_string(missing) + " missing, " +
         std::to_string(doubled) + " doubled, " + std::to_string(stray) + " stray";
}

CoverageCheck& CoverageCheck::operator+=(const CoverageCheck& o) {
  inside += o.inside, missing += o.missing, doubled += o.doubled, stray += o.stray;
  return *this;
}

CoverageCheck check_coverage(const Coverage& c, const std::function<bool(int, int)>& inside) {
  CoverageCheck r;
  for (int j = 0; j < c.height(); ++j)
    for (int i = 0; i < c.width(); ++i) {
      const int n = c.at(i, j);
      const bool in = inside(i, j);
      r.inside += in;
      r.missing += in && n == 0;
      r.doubled += n >= 2;
      r.stray += !in && n > 0;
    }
  return r;
}

namespace {

// ---- Small helpers -----------------------------------------------------------------------------

std::string num(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

PixelPoint P(double x, double y) { return {x, y}; }

// Rotation by `deg` about c, with exact values at the quarter turns (0 and 90 stay exact).
PixelPoint rotate(PixelPoint p, PixelPoint c, double deg) {
  double s = std::sin(deg * std::numbers::pi / 180), co = std::cos(deg * std::numbers::pi / 180);
  if (std::fmod(deg, 90.0) == 0) s = std::round(s), co = std::round(co);
  const double dx = double(p.x - c.x), dy = double(p.y - c.y);
  return P(double(c.x) + co * dx - s * dy, double(c.y) + s * dx + co * dy);
}

Scene image(int w, int h, Arithmetic a) {
  Scene s;
  s.file = "(hard case)";
  s.width = w, s.height = h;
  s.arithmetic = a;
  return s;
}

// The rasterizer's input, built by hand: pixel coordinates, a depth per vertex (0.5 if none).
ScreenOut screen_of(const std::vector<Outline>& polys,
                    const std::vector<std::vector<double>>& z = {}) {
  ScreenOut out;
  for (uint32_t k = 0; k < polys.size(); ++k) {
    for (size_t v = 0; v < polys[k].size(); ++v)
      out.vertices.push_back(
          {double(polys[k][v].x), double(polys[k][v].y), z.empty() ? 0.5 : z[k][v], 1.0});
    out.close(k);
  }
  return out;
}

RasterOut rasterize(int w, int h, Arithmetic a, const std::vector<Outline>& polys) {
  return raster_stage(image(w, h, a), screen_of(polys), nullptr);
}

// Draws a tiling and checks its union: inside the outline(s) exactly once, nothing outside.
CoverageCheck tiling_check(int w, int h, Arithmetic a, const std::vector<Outline>& tiles,
                           const std::vector<Outline>& outline, Coverage* keep = nullptr) {
  Coverage c(w, h);
  c.add(rasterize(w, h, a, tiles));
  const CentreTest ref(outline, a);
  if (keep) *keep = c;
  return check_coverage(c, ref.fn());
}

void put(HardCaseResult& r, const CoverageCheck& c, const std::string& prefix = "") {
  r.numbers[prefix + "inside"] = double(c.inside);
  r.numbers[prefix + "missing"] = double(c.missing);
  r.numbers[prefix + "doubled"] = double(c.doubled);
  r.numbers[prefix + "stray"] = double(c.stray);
}

// Pixels where two coverages differ; `dx`, `dy` shift the second relative to the first.
long differ(const Coverage& a, const Coverage& b, int dx = 0, int dy = 0) {
  long n = 0;
  for (int j = 0; j < b.height(); ++j)
    for (int i = 0; i < b.width(); ++i) {
      const int ia = i - dx, ja = j - dy;
      const int va = ia >= 0 && ja >= 0 && ia < a.width() && ja < a.height() ? a.at(ia, ja) : 0;
      n += va != b.at(i, j);
    }
  return n;
}

// The boundary of an n x n grid of vertices at(i, j), through every vertex on it: after
// rounding and snapping the vertices along a side are no longer exactly collinear, and the
// union of the tiles follows them, not the straight line between the corners.
template <class At>
Outline grid_outline(const At& at, int n) {
  Outline o;
  for (int i = 0; i < n; ++i) o.push_back(at(i, 0));
  for (int j = 0; j < n; ++j) o.push_back(at(n, j));
  for (int i = n; i > 0; --i) o.push_back(at(i, n));
  for (int j = n; j > 0; --j) o.push_back(at(0, j));
  return o;
}

// ---- Whole-pipeline helpers --------------------------------------------------------------------

// A scene seen by the default camera (eye at the origin looking down +z, up +y), so that the
// world and eye coordinates coincide and the vertices below are eye coordinates (E6 is the
// identity). Every polygon is its own object with culling off: all of them are drawn.
Scene eye_scene(int w, int h, double D, double F, Arithmetic a,
                DepthFormat f = DepthFormat::Float32) {
  Scene s = image(w, h, a);
  s.camera.D = D, s.camera.F = F, s.camera.h = 1.0;
  s.shading = Shading::None;
  s.depth_format = f;
  return s;
}

void add_polygon(Scene& s, const std::vector<dvec3>& corners) {
  Object o;
  o.path = o.name = "objects[" + std::to_string(s.objects.size()) + "]";
  o.cull = false;
  o.vertices = corners;
  o.face_offsets = {0};
  for (uint32_t k = 0; k < corners.size(); ++k) o.corners.push_back(k);
  o.face_offsets.push_back(uint32_t(corners.size()));
  s.objects.push_back(std::move(o));
}

struct Stages : StageOutputs {
  Plan plan;
};

Stages run_stages(const Scene& scene) {
  Stages s;
  s.plan = make_plan(scene);
  Recorder off;
  static_cast<StageOutputs&>(s) = run_pipeline(scene, s.plan, off).stages;
  return s;
}

// The reference for E10-E15: the view volume written in eye space (|xe| <= a h ze / D,
// |ye| <= h ze / D, D <= ze <= F; each plane is E11's boundary times a positive factor),
// Sutherland-Hodgman in long double, then E14 and E15 directly from eye coordinates.
Outline reference_projection(const std::vector<dvec3>& eye, const Camera& cam, int w, int h) {
  struct L3 {
    long double x, y, z;
  };
  const long double D = cam.D, F = cam.F, hh = cam.h, a = (long double)w / h;
  auto value = [&](int plane, const L3& v) -> long double {
    switch (plane) {
      case 0: return a * hh * v.z / D + v.x;  // left
      case 1: return a * hh * v.z / D - v.x;  // right
      case 2: return hh * v.z / D + v.y;      // bottom
      case 3: return hh * v.z / D - v.y;      // top
      case 4: return v.z - D;                 // near
      default: return F - v.z;                // far
    }
  };
  std::vector<L3> p, q;
  for (const dvec3& v : eye) p.push_back({v.x, v.y, v.z});
  for (int plane = 0; plane < 6 && p.size() >= 3; ++plane) {
    q.clear();
    for (size_t i = 0; i < p.size(); ++i) {
      const L3 &A = p[i], &B = p[(i + 1) % p.size()];
      const long double fa = value(plane, A), fb = value(plane, B);
      if (fa >= 0) q.push_back(A);
      if ((fa > 0 && fb < 0) || (fa < 0 && fb > 0)) {
        const long double t = fa / (fa - fb);
        q.push_back({A.x + t * (B.x - A.x), A.y + t * (B.y - A.y), A.z + t * (B.z - A.z)});
      }
    }
    p.swap(q);
  }
  Outline out;
  if (p.size() < 3) return out;
  for (const L3& v : p) {
    const long double xs = D * v.x / (a * hh * v.z), ys = D * v.y / (hh * v.z);
    out.push_back({(xs + 1) / 2 * w, (1 - ys) / 2 * h});
  }
  return out;
}

// The ScreenOut polygon drawn for source polygon `id`, or -1 if it was culled or clipped away.
int screen_index(const ScreenOut& s, uint32_t id) {
  for (uint32_t k = 0; k < s.size(); ++k)
    if (s.ids[k] == id) return int(k);
  return -1;
}

// What the clip and screen stages hand on: finite, w > 0, and on the screen up to rounding.
struct AfterClip {
  size_t vertices = 0, not_finite = 0, w_not_positive = 0, off_screen = 0;
  double min_w = INFINITY;
  bool ok() const { return not_finite == 0 && w_not_positive == 0 && off_screen == 0; }
  std::string text() const {
    return std::to_string(vertices) + " clipped vertices, " + std::to_string(not_finite) +
           " not finite, " + std::to_string(w_not_positive) + " with w <= 0 (min w " + num(min_w) +
           "), " + std::to_string(off_screen) + " off the screen";
  }
};

AfterClip after_clip(const Stages& st, int w, int h) {
  AfterClip r;
  // every corner drawn, as before the vertices were shared
  for (uint32_t k : st.clip.corner_vertex) {
    const dvec4& p = st.clip.vertices[k].p;
    const ScreenVertex& s = st.screen.vertices[k];
    ++r.vertices;
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                        std::isfinite(p.w) && std::isfinite(s.x) && std::isfinite(s.y) &&
                        std::isfinite(s.z) && std::isfinite(s.inv_w);
    r.not_finite += !finite;
    r.w_not_positive += !(p.w > 0);
    r.min_w = std::min(r.min_w, p.w);
    const double slack = 1e-9 * std::max(w, h);  // clipping is exact only up to rounding
    r.off_screen += !(s.x >= -slack && s.x <= w + slack && s.y >= -slack && s.y <= h + slack);
  }
  return r;
}

// ---- Case 1: watertight meshes
// -------------------------------------------------------------------

// A fan of 360 triangles (outer edges 0.39 px) and a small fan of 12 about a pixel centre
// (every edge shorter than a pixel, all of them meeting at a centre).
HardCaseResult watertight_fan(Arithmetic a) {
  HardCaseResult r;
  std::vector<Outline> tiles, outline;
  auto fan = [&](PixelPoint c, double radius, int n) {
    Outline rim;
    for (int k = 0; k < n; ++k) {
      const double t = 2 * std::numbers::pi * k / n + 0.01;
      rim.push_back(P(double(c.x) + radius * std::cos(t), double(c.y) + radius * std::sin(t)));
    }
    for (int k = 0; k < n; ++k) tiles.push_back({c, rim[k], rim[(k + 1) % n]});
    outline.push_back(rim);
  };
  fan(P(31.37, 32.81), 22.3, 360);
  fan(P(10.5, 60.5), 0.9, 12);
  const CoverageCheck c = tiling_check(64, 64, a, tiles, outline);
  r.holds = c.ok();
  r.detail =
      "fans of 360 (r 22.3, rim edges 0.39 px) and 12 (r 0.9 about a pixel centre): " + c.text();
  put(r, c);
  return r;
}

// A wavy strip whose top and bottom edges are 0.43 px long, and a closed strip round a ring
// (a tiling with a hole), its edges 0.31 to 0.36 px long.
HardCaseResult watertight_strip(Arithmetic a) {
  HardCaseResult r;
  std::vector<Outline> tiles, outline;
  Outline top, bottom;
  for (int k = 0; k <= 136; ++k) {
    const double x = 2.17 + 0.43 * k, xb = x + 0.215;
    top.push_back(P(x, 20 + 6 * std::sin(x / 5.3)));
    bottom.push_back(P(xb, 20 + 6 * std::sin(xb / 5.3) + 7.9 + 2 * std::cos(xb / 3.1)));
  }
  for (size_t k = 0; k + 1 < top.size(); ++k) {
    tiles.push_back({top[k], bottom[k], top[k + 1]});
    tiles.push_back({top[k + 1], bottom[k], bottom[k + 1]});
  }
  Outline strip = top;
  strip.insert(strip.end(), bottom.rbegin(), bottom.rend());
  outline.push_back(strip);
  const PixelPoint c = P(32.3, 50.2);
  const int n = 160;
  Outline inner, outer;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    inner.push_back(P(double(c.x) + 8.0 * std::cos(t), double(c.y) + 8.0 * std::sin(t)));
    outer.push_back(P(double(c.x) + 9.1 * std::cos(t + std::numbers::pi / n),
                      double(c.y) + 9.1 * std::sin(t + std::numbers::pi / n)));
  }
  for (int k = 0; k < n; ++k) {
    tiles.push_back({inner[k], outer[k], inner[(k + 1) % n]});
    tiles.push_back({inner[(k + 1) % n], outer[k], outer[(k + 1) % n]});
  }
  outline.push_back(outer), outline.push_back(inner);
  const CoverageCheck chk = tiling_check(64, 64, a, tiles, outline);
  r.holds = chk.ok();
  r.detail = std::to_string(tiles.size()) + " triangles (a wavy strip and a ring): " + chk.text();
  put(r, chk);
  return r;
}

// A rotated 5 x 5 grid of quads, each split on one diagonal and then on the other: both
// versions tile the same region, so they must cover the same pixels, each once.
HardCaseResult watertight_split_quads(Arithmetic a) {
  HardCaseResult r;
  CoverageCheck total;
  long apart = 0;
  const PixelPoint c = P(32.2, 31.9);
  const double cell = 3.9;
  const int n = 5;
  for (double deg : {15.0, 33.7, 60.0}) {
    auto at = [&](int i, int j) {
      return rotate(P(double(c.x) + (i - n / 2.0) * cell, double(c.y) + (j - n / 2.0) * cell), c,
                    deg);
    };
    std::vector<Outline> split[2];
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const PixelPoint q[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
        split[0].push_back({q[0], q[1], q[2]}), split[0].push_back({q[0], q[2], q[3]});
        split[1].push_back({q[0], q[1], q[3]}), split[1].push_back({q[1], q[2], q[3]});
      }
    const Outline outline = grid_outline(at, n);
    Coverage cov[2] = {Coverage(64, 64), Coverage(64, 64)};
    for (int s = 0; s < 2; ++s) total += tiling_check(64, 64, a, split[s], {outline}, &cov[s]);
    apart += differ(cov[0], cov[1]);
  }
  r.holds = total.ok() && apart == 0;
  r.detail = "3 angles x 2 splits of 25 quads: " + total.text() + "; the two splits differ at " +
             std::to_string(apart) + " pixels";
  put(r, total);
  r.numbers["differ"] = double(apart);
  return r;
}

// A 4 x 4 grid of 4.7 px quads and a 16 x 16 grid of 0.85 px quads, drawn as quads, rotated
// through ten angles from 0 to 90 degrees.
HardCaseResult watertight_rotated_grid(Arithmetic a) {
  HardCaseResult r;
  CoverageCheck total;
  int angles = 0;
  for (double deg : {0.0, 7.5, 15.0, 22.5, 30.0, 45.0, 60.0, 75.0, 82.5, 90.0}) {
    std::vector<Outline> tiles, outline;
    auto grid = [&](PixelPoint c, int n, double cell) {
      auto at = [&](int i, int j) {
        return rotate(P(double(c.x) + (i - n / 2.0) * cell, double(c.y) + (j - n / 2.0) * cell), c,
                      deg);
      };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          tiles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      outline.push_back(grid_outline(at, n));
    };
    grid(P(40.1, 39.7), 4, 4.7);
    grid(P(12.3, 12.9), 16, 0.85);
    total += tiling_check(64, 64, a, tiles, outline);
    ++angles;
  }
  r.holds = total.ok();
  r.detail = std::to_string(angles) + " angles (0 to 90 degrees), 272 quads each: " + total.text();
  put(r, total);
  return r;
}

// ---- Case 2: vertex order and whole-pixel shifts
// -------------------------------------------------

// Two triangles sharing a diagonal through pixel centres (ties on every row), and a quad. The
// edge (3.1, 21.7)-(25.5, 24.5) has slope 8: in decimal it passes through the centres
// (9.5, 22.5) and (17.5, 23.5), in binary it misses them by about 1e-15 px.
std::vector<Outline> order_scene(double dx = 0, double dy = 0) {
  auto p = [&](double x, double y) { return P(x + dx, y + dy); };
  return {{p(1.5, 0.5), p(25.5, 24.5), p(22.3, 2.9)},
          {p(1.5, 0.5), p(3.1, 21.7), p(25.5, 24.5)},
          {p(26.9, 3.1), p(30.7, 9.8), p(28.2, 29.6), p(26.1, 12.0)}};
}

// Every order of a polygon's corners: the n rotations, each in both windings.
std::vector<Outline> orders(const Outline& v) {
  std::vector<Outline> all;
  const size_t n = v.size();
  for (int wind = 0; wind < 2; ++wind)
    for (size_t s = 0; s < n; ++s) {
      Outline o;
      for (size_t k = 0; k < n; ++k) o.push_back(v[wind ? (s + n - k) % n : (s + k) % n]);
      all.push_back(o);
    }
  return all;
}

HardCaseResult vertex_order(Arithmetic a) {
  HardCaseResult r;
  const int W = 32, H = 32;
  const std::vector<Outline> base = order_scene();
  const RasterOut b = rasterize(W, H, a, base);
  std::vector<Coverage> want;
  for (uint32_t k = 0; k < base.size(); ++k) want.emplace_back(W, H), want.back().add(b, k, k + 1);
  // The base order against the reference: the two triangles tile the quad they make.
  Coverage all(W, H);
  all.add(b);
  const CoverageCheck chk = check_coverage(
      all, CentreTest({{base[0][0], base[0][2], base[0][1], base[1][1]}, base[2]}, a).fn());
  const std::vector<Outline> t1 = orders(base[0]), t2 = orders(base[1]), q = orders(base[2]);
  long diff = 0;
  int runs = 0;
  for (size_t i = 0; i < t1.size(); ++i)
    for (size_t j = 0; j < t2.size(); ++j, ++runs) {
      const RasterOut got = rasterize(W, H, a, {t1[i], t2[j], q[(i * t2.size() + j) % q.size()]});
      for (uint32_t k = 0; k < 3; ++k) {
        Coverage c(W, H);
        c.add(got, k, k + 1);
        diff += differ(want[k], c);
      }
    }
  // The property is about order alone; the reference check is reported beside it (float and
  // double can miss it on a centre 1e-15 px from an edge without any order mattering).
  r.holds = diff == 0;
  r.detail =
      std::to_string(runs) +
      " orders of 2 triangles (6 each) and a quad (8): " + std::to_string(diff) +
      " pixels differ from the first order; the first order against the reference: " + chk.text();
  put(r, chk);
  r.numbers["differ"] = double(diff);
  return r;
}

HardCaseResult integer_shift(Arithmetic a) {
  HardCaseResult r;
  const int S = 4096, W = 32, H = 32;
  Coverage base(W, H), right(W + S, H), down(W, H + S);
  base.add(rasterize(W, H, a, order_scene()));
  right.add(rasterize(W + S, H, a, order_scene(S, 0)));
  down.add(rasterize(W, H + S, a, order_scene(0, S)));
  const long dx = differ(base, right, S, 0), dy = differ(base, down, 0, S);
  long covered = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) covered += base.at(i, j) > 0;
  r.holds = dx == 0 && dy == 0;
  r.detail = std::to_string(covered) + " pixels covered; shifted by 4096 px right, " +
             std::to_string(dx) + " differ; shifted 4096 px down, " + std::to_string(dy) +
             " differ";
  r.numbers["differ_x"] = double(dx), r.numbers["differ_y"] = double(dy);
  return r;
}

// ---- Case 3: vertices a hair from pixel centres ------------------------------------------------

// An 8 x 8 mesh on a 6 px grid of pixel centres, each vertex moved by 0 or +-2^-14 px in x
// and y (so (0,0) is at (0.5, 0.49993896484375) and (1,1) at (6.50006103515625, 6.5)). Exact
// snaps them all onto the centres; float and double see them a hair off. Quads are split on
// alternating diagonals.
HardCaseResult near_centre_vertices(Arithmetic a) {
  HardCaseResult r;
  const int n = 8;
  const double d = 1.0 / 16384;
  auto at = [&](int i, int j) {
    int ex = (i * 7 + j * 3) % 3 - 1, ey = (i * 5 + j * 11 + 1) % 3 - 1;
    if (i == 0 && j == 0) ex = 0, ey = -1;
    if (i == 1 && j == 1) ex = 1, ey = 0;
    return P(0.5 + 6 * i + ex * d, 0.5 + 6 * j + ey * d);
  };
  std::vector<Outline> tiles;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const PixelPoint q[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      if ((i + j) % 2 == 0)
        tiles.push_back({q[0], q[1], q[2]}), tiles.push_back({q[0], q[2], q[3]});
      else
        tiles.push_back({q[0], q[1], q[3]}), tiles.push_back({q[1], q[2], q[3]});
    }
  const CoverageCheck c = tiling_check(52, 52, a, tiles, {grid_outline(at, n)});
  r.holds = c.ok();
  r.detail = "128 triangles, every vertex within 2^-14 px of a pixel centre: " + c.text();
  put(r, c);
  return r;
}

// ---- Case 4: behind the eye and across the near plane -------------------------------------------

HardCaseResult near_plane(Arithmetic a) {
  HardCaseResult r;
  const int W = 64, H = 48;
  const double D = 1, F = 50;
  Scene s = eye_scene(W, H, D, F, a);
  const std::vector<std::vector<dvec3>> polys = {
      {{-3, -2, 4}, {2.5, -1, 6}, {0.5, 1.5, -3}},                   // one vertex behind the eye
      {{-1, -0.5, 0.5}, {1, -0.5, 0.5}, {1, 0.7, 3}, {-1, 0.7, 3}},  // a quad across the near plane
      {{0.3, 0.2, 0}, {2, -1, 5}, {-2, 0.5, 8}},                     // a vertex at ze = 0: w = 0
      {{0.1, 0.1, 1.0}, {1.5, 1.0, 4}, {-1, 1.2, 2}},                // a vertex on the near plane
      {{0, 0, -1}, {1, 0, -2}, {0, 1, -3}},                          // wholly behind the eye
      // far behind: a naive divide flips it
      {{-40, 3, -20}, {0.7, -0.4, 3}, {1.9, 0.6, 9}},
      {{-2, -1, 30}, {2, -1, 30}, {0, 1, 80}},                   // across the far plane
      {{5, -10, 10}, {5, 10, 10}, {5, 60, 200}, {5, -60, 200}},  // a wall from ze = 10 to 4 F
  };
  int behind = 0;
  for (const auto& p : polys) {
    add_polygon(s, p);
    for (const dvec3& v : p) behind += v.z <= 0;
  }
  const Stages st = run_stages(s);
  const AfterClip ac = after_clip(st, W, H);
  // Every fragment's depth: the span ends (E18 interpolates between them and the depth stage
  // keeps each pixel between them), and what the z-buffer holds.
  double zmin = INFINITY, zmax = -INFINITY;
  long fragments = 0;
  for (const Span& sp : st.raster.spans) {
    zmin = std::min({zmin, sp.za, sp.zb}), zmax = std::max({zmax, sp.za, sp.zb});
    fragments += sp.last - sp.first + 1;
  }
  for (float z : st.depth.z)
    if (z < 1.0f) zmin = std::min(zmin, double(z)), zmax = std::max(zmax, double(z));
  auto ze_of = [&](double zs) { return D / (1 - zs * (F - D) / F); };  // E14 inverted
  // E13's new vertex P0 + t (P1 - P0) lands on its plane only up to rounding, so zs may pass 0
  // or 1 by an ulp or so; more than 4 ulp (or a NaN) is a real escape from [D, F].
  const double eps = 4 * std::numeric_limits<double>::epsilon();
  const bool depth_ok = fragments == 0 || (zmin >= -eps && zmax <= 1 + eps);
  const double beyond = std::max(0.0, std::max(-zmin, zmax - 1));
  // Coverage, polygon by polygon, against the long-double clip and projection.
  long diff = 0, ref_pixels = 0;
  for (uint32_t id = 0; id < polys.size(); ++id) {
    const Outline ref = reference_projection(polys[id], s.camera, W, H);
    Coverage c(W, H);
    if (const int k = screen_index(st.screen, id); k >= 0)
      c.add(st.raster, uint32_t(k), uint32_t(k) + 1);
    const CoverageCheck chk = check_coverage(c, CentreTest(ref, a).fn());
    diff += chk.missing + chk.stray + chk.doubled;
    ref_pixels += chk.inside;
  }
  r.holds = ac.ok() && depth_ok && diff == 0;
  r.detail = std::to_string(polys.size()) + " polygons, " + std::to_string(behind) +
             " vertices at ze <= 0; " + ac.text() + "; " + std::to_string(fragments) +
             " fragments, zs in [" + num(zmin, 17) + ", " + num(zmax, 17) + "], ze in [" +
             num(ze_of(zmin), 6) + ", " + num(ze_of(zmax), 6) + "] (D = 1, F = 50" +
             (beyond > 0 ? "; zs leaves [0, 1] by " + num(beyond, 2) +
                               ", within the 4-ulp rounding allowance"
                         : std::string()) +
             "); " + std::to_string(diff) + " of " + std::to_string(ref_pixels) +
             " reference pixels differ";
  r.numbers["differ"] = double(diff), r.numbers["zs_min"] = zmin, r.numbers["zs_max"] = zmax,
  r.numbers["zs_beyond"] = beyond;
  r.numbers["w_not_positive"] = double(ac.w_not_positive),
  r.numbers["not_finite"] = double(ac.not_finite);
  return r;
}

// ---- Case 5: huge coordinates ------------------------------------------------------------------

// Fans of 16 triangles, radius 70000: one facing the eye at ze = 2 (its rim 35000 w outside
// the side planes), centred on the view axis so its spokes cross pixel centres; one on the
// ground y = -1.5 about the point under the eye (its centre at w = 0, half of it behind the eye).
HardCaseResult huge_coordinates(Arithmetic a) {
  HardCaseResult r;
  const int W = 64, H = 64;
  const double R = 70000;
  CoverageCheck total;
  AfterClip all;
  double reach = 0;  // the largest |x| / w or |y| / w of the facing fan's vertices
  for (int fan = 0; fan < 2; ++fan) {
    Scene s = eye_scene(W, H, 1, 100, a);
    const dvec3 c = fan == 0 ? dvec3(0, 0, 2) : dvec3(0, -1.5, 0);
    std::vector<dvec3> rim;
    for (int k = 0; k < 16; ++k) {
      const double t = 2 * std::numbers::pi * k / 16;
      rim.push_back(fan == 0 ? c + dvec3(R * std::cos(t), R * std::sin(t), 0)
                             : c + dvec3(R * std::cos(t), 0, R * std::sin(t)));
      if (fan == 0)
        reach = std::max(
            {reach, std::abs(rim.back().x) / rim.back().z, std::abs(rim.back().y) / rim.back().z});
    }
    for (int k = 0; k < 16; ++k) add_polygon(s, {c, rim[k], rim[(k + 1) % 16]});
    const Stages st = run_stages(s);
    const AfterClip ac = after_clip(st, W, H);
    all.vertices += ac.vertices, all.not_finite += ac.not_finite,
        all.w_not_positive += ac.w_not_positive;
    all.off_screen += ac.off_screen, all.min_w = std::min(all.min_w, ac.min_w);
    Coverage cov(W, H);
    cov.add(st.raster);
    total += check_coverage(cov, CentreTest(reference_projection(rim, s.camera, W, H), a).fn());
  }
  r.holds = all.ok() && total.ok();
  r.detail = "2 fans of radius 70000 (the facing one reaching " + num(reach, 4) +
             " w outside, the ground one from w = 0 to behind the eye): " + all.text() + "; " +
             total.text();
  put(r, total);
  r.numbers["not_finite"] = double(all.not_finite),
  r.numbers["w_not_positive"] = double(all.w_not_positive);
  return r;
}

// ---- Case 6: slivers and needles, zero area
// -------------------------------------------------------

HardCaseResult slivers_needles(Arithmetic a) {
  HardCaseResult r;
  const int W = 1024, H = 64;
  struct Sliver {
    Outline v;
    std::vector<double> z;
  };
  const std::vector<Sliver> slivers = {
      {{P(0, 0), P(1000, 1), P(1000, 1.01)}, {0.1, 0.9, 0.2}},
      {{P(1.3, 2.2), P(1020.6, 2.8), P(1020.6, 2.8004)}, {0.0, 0.95, 0.5}},
      // nearly vertical, on a column of centres
      {{P(500.499, 0.2), P(500.502, 0.3), P(500.5, 7.9)}, {0.0, 0.95, 0.5}},
      {{P(10.5, 3.5), P(1009.5, 7.5), P(1009.49, 7.501)}, {0.3, 0.7, 0.1}},
      // apex on a centre
      {{P(0.5, 5.5), P(1000.5, 5.5 + 1.0 / 64), P(1000.5, 5.5 - 1.0 / 128)}, {0.95, 0.0, 0.5}},
      // 64 rows, 0.2 px at its widest
      {{P(2.3, 0.1), P(1001.7, 63.8), P(1001.9, 63.8)}, {0.0, 0.9, 0.3}},
  };
  long spans = 0, fragments = 0, bad_span = 0, bad_weight = 0, bad_depth = 0, dropped = 0, diff = 0;
  double tmin = INFINITY, tmax = -INFINITY;
  Plan plan;  // depth test on
  for (const Sliver& sl : slivers) {
    const Scene sc = image(W, H, a);
    const ScreenOut screen = screen_of({sl.v}, {sl.z});
    const RasterOut ras = raster_stage(sc, screen, nullptr);
    const DepthOut dep = depth_stage(sc, plan, screen, ras, nullptr);
    const double lo = *std::min_element(sl.z.begin(), sl.z.end()),
                 hi = *std::max_element(sl.z.begin(), sl.z.end());
    for (const Span& s : ras.spans) {
      ++spans;
      bad_span += !(std::isfinite(s.xa) && std::isfinite(s.xb) && s.za >= lo && s.za <= hi &&
                    s.zb >= lo && s.zb <= hi);
      for (int i = s.first; i <= s.last; ++i, ++fragments) {
        // The span's depth parameter at the centre, and E18's depth there, before any clamp.
        const double t = (i + 0.5 - s.xa) / (s.xb - s.xa);
        const double z = s.za + (i + 0.5 - s.xa) * ((s.zb - s.za) / (s.xb - s.xa));
        tmin = std::min(tmin, t), tmax = std::max(tmax, t);
        bad_weight += !(t >= 0 && t <= 1);
        bad_depth +=
            !(z >= std::min(s.za, s.zb) && z <= std::max(s.za, s.zb) && z >= lo && z <= hi);
        const size_t px = size_t(s.y) * W + i;
        dropped += dep.owner[px] < 0 || !std::isfinite(dep.z[px]);  // alone, every fragment is kept
      }
    }
    Coverage c(W, H);
    c.add(ras);
    const CoverageCheck chk = check_coverage(c, CentreTest(sl.v, a).fn());
    diff += chk.missing + chk.doubled + chk.stray;
  }
  // The property is about interpolation; coverage against the reference is reported beside it
  // (float and double can miss a centre that lies on an edge in decimal but not in binary).
  r.holds = bad_span == 0 && bad_weight == 0 && bad_depth == 0 && dropped == 0;
  r.detail = std::to_string(slivers.size()) + " slivers, " + std::to_string(spans) + " spans, " +
             std::to_string(fragments) + " fragments: " + std::to_string(bad_span) +
             " spans with x not finite or z outside the vertices' z, weights in [" + num(tmin, 6) +
             ", " + num(tmax, 6) + "] (" + std::to_string(bad_weight) + " outside [0, 1]), " +
             std::to_string(bad_depth) +
             " depths outside the span's end depths or the vertices' z, " +
             std::to_string(dropped) + " fragments dropped by the z-buffer, " +
             std::to_string(diff) + " pixels differ from the reference";
  r.numbers["bad_weight"] = double(bad_weight), r.numbers["bad_depth"] = double(bad_depth);
  r.numbers["differ"] = double(diff), r.numbers["fragments"] = double(fragments);
  return r;
}

HardCaseResult zero_area(Arithmetic a) {
  HardCaseResult r;
  const int W = 64, H = 16;
  const double q = 1.0 / 1024;  // a quarter of the 1/256 snapping step
  const std::vector<Outline> polys = {
      // collinear, through pixel centres
      {P(2.5, 0.5), P(6.5, 4.5), P(10.5, 8.5)},
      {P(10.3, 1.2), P(20.3, 3.2), P(30.3, 5.2)},                   // collinear in decimal
      {P(5.5, 5.5), P(5.5, 5.5), P(40.5, 12.5)},                    // a repeated corner
      {P(7.5, 7.5), P(7.5, 7.5), P(7.5, 7.5)},                      // a point
      {P(1.5, 10.5), P(20.5, 10.5), P(40.5, 10.5), P(60.5, 10.5)},  // a horizontal line on centres
      // a vertical line on centres, doubling back
      {P(50.5, 0.5), P(50.5, 15.5), P(50.5, 5.5)},
      {P(3, 3), P(9, 9)},  // two corners
      {P(4, 4)},           // one corner
      {},                  // none
      // Zero area only after snapping: every y (or x) is within 1/512 px of 2.5 (or 30.5).
      {P(2, 2.5 - q), P(40, 2.5 - q), P(21, 2.5 + q)},
      {P(30.5 - q, 1.0), P(30.5 + q, 15.0), P(30.5 - q / 2, 8.0)},
      {P(10.2, 12.5), P(50.2, 12.5 + q / 2), P(30.2, 12.5 - q / 4)},
  };
  const RasterOut ras = rasterize(W, H, a, polys);
  long diff = 0, degenerate_pixels = 0, degenerate = 0, expected = 0;
  for (uint32_t k = 0; k < polys.size(); ++k) {
    Coverage c(W, H);
    c.add(ras, k, k + 1);
    const CentreTest ref(polys[k], a);
    const CoverageCheck chk = check_coverage(c, ref.fn());
    diff += chk.missing + chk.doubled + chk.stray;
    expected += chk.inside;
    if (k < 9) {  // zero area as given
      ++degenerate;
      for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) degenerate_pixels += c.at(i, j);
    }
  }
  r.holds = diff == 0 && degenerate_pixels == 0;
  r.detail =
      std::to_string(degenerate) + " polygons of zero area: " + std::to_string(degenerate_pixels) +
      " pixels; 3 of zero area only after snapping: the reference of this arithmetic expects " +
      std::to_string(expected) + " pixels, " + std::to_string(diff) + " differ";
  r.numbers["degenerate_pixels"] = double(degenerate_pixels), r.numbers["differ"] = double(diff);
  r.numbers["expected"] = double(expected);
  return r;
}

// ---- Case 7: a long edge with a slope binary cannot hold
// -------------------------------------------

// A parallelogram 2.75 px wide whose left and right edges fall 409.6 px over 4096 scanlines
// (dx/dy = 0.1). Exact: every span end is compared with E16's fraction on the snapped
// vertices; float and double: the incremental x is compared with E16 in long double.
HardCaseResult long_edge_drift(Arithmetic a) {
  HardCaseResult r;
  const int W = 416, H = 4096;
  const Outline par = {P(0.3, 0), P(3.0, 0), P(3.0 + 409.6, 4096), P(0.3 + 409.6, 4096)};
  const RasterOut ras = rasterize(W, H, a, {par});
  Coverage c(W, H);
  c.add(ras);
  const CoverageCheck chk = check_coverage(c, CentreTest(par, a).fn());
  double drift = 0, rel = 0;  // the largest |x - E16| in px, and in units of x's own rounding
  int drift_row = -1;
  long decisions_off = 0;
  const bool exact = a == Arithmetic::Exact;
  for (const Span& s : ras.spans) {
    for (int side = 0; side < 2; ++side) {
      const PixelPoint p0 = par[side ? 1 : 0], p1 = par[side ? 2 : 3];
      const double x = side ? s.xb : s.xa;
      long double truth;
      if (exact) {
        const int64_t tx = int64_t(std::nearbyint(double(p0.x) * 256)),
                      ty = int64_t(std::nearbyint(double(p0.y) * 256));
        const int64_t bx = int64_t(std::nearbyint(double(p1.x) * 256)),
                      by = int64_t(std::nearbyint(double(p1.y) * 256));
        // E16 at y = j + 1/2 as the fraction n / d pixels; E17's first centre at or right of it.
        const int64_t n = tx * (by - ty) + (256 * int64_t(s.y) + 128 - ty) * (bx - tx),
                      d = 256 * (by - ty);
        // ceil((2n - d) / 2d): i + 1/2 >= n / d
        const int64_t first = -floor_div(-(2 * n - d), 2 * d);
        decisions_off += side ? (s.last != first - 1) : (s.first != first);
        truth = (long double)n / d;
        rel = std::max(rel, double(std::abs(x - truth) / (std::nextafter(x, INFINITY) - x)));
      } else {
        truth = p0.x + (s.y + 0.5L - p0.y) * (p1.x - p0.x) / (p1.y - p0.y);
      }
      const double dev = double(std::abs(x - truth));
      if (dev > drift) drift = dev, drift_row = s.y;
    }
  }
  r.numbers["drift"] = drift, r.numbers["differ"] = double(chk.missing + chk.stray + chk.doubled);
  r.numbers["scanlines"] = double(ras.spans.size());
  put(r, chk);
  if (exact) {
    r.holds = chk.ok() && decisions_off == 0 && rel <= 0.5 && ras.spans.size() == size_t(H);
    r.detail = std::to_string(ras.spans.size()) +
               " scanlines: first and last pixel differ from E16's exact fraction on " +
               std::to_string(decisions_off) + "; the reported x is " + num(drift, 2) + " px (" +
               num(rel, 2) + " ulp) from it at most; " + chk.text();
  } else {
    r.holds = chk.ok() && ras.spans.size() == size_t(H);
    r.detail = "max drift " + num(drift, 3) + " px over " + std::to_string(ras.spans.size()) +
               " scanlines (at row " + std::to_string(drift_row) +
               "); against the exact coverage of its vertices: " + chk.text();
  }
  return r;
}

// ---- Case 9: T-junctions ---------------------------------------------------------------------

// A long triangle A C B and, across its edge A B, two triangles that meet at M, 0.45 px off
// A B on their side: the sliver A M B is covered by no one. Splitting A B at M (the long
// polygon becomes A C B M) closes it.
HardCaseResult t_junction(Arithmetic a) {
  HardCaseResult r;
  const int W = 64, H = 64;
  const PixelPoint A = P(3.3, 5.1), B = P(60.7, 57.4), C = P(55.2, 4.4), D = P(6.1, 59.3);
  const double nx = -double(B.y - A.y), ny = double(B.x - A.x), len = std::hypot(nx, ny),
               off = 0.45;
  const PixelPoint M =
      P(double(A.x + B.x) / 2 + off * nx / len, double(A.y + B.y) / 2 + off * ny / len);
  const Outline outline = {A, C, B, D};
  Coverage unsplit(W, H);
  const CoverageCheck u =
      tiling_check(W, H, a, {{A, C, B}, {A, M, D}, {M, B, D}}, {outline}, &unsplit);
  const CoverageCheck s = tiling_check(W, H, a, {{A, C, B, M}, {A, M, D}, {M, B, D}}, {outline});
  // The cracks should be exactly the centres in the sliver A M B.
  const CentreTest gap(Outline{A, M, B}, a);
  long gap_centres = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) gap_centres += gap.inside(i, j);
  r.holds = s.ok();
  r.detail = "unsplit: " + std::to_string(u.missing) + " cracks (the sliver A M B holds " +
             std::to_string(gap_centres) + " centres), " + std::to_string(u.doubled) +
             " doubled; split at M: " + s.text();
  r.numbers["cracks_unsplit"] = double(u.missing), r.numbers["gap_centres"] = double(gap_centres);
  r.numbers["doubled_unsplit"] = double(u.doubled);
  put(r, s);
  return r;
}

// ---- Case 10: NaN or infinity in the input
// ----------------------------------------------------------

// Each bad input must raise an InputError whose message names the place: the JSON path of the
// vertex, or the OBJ file and line. Nothing may be drawn from it.
HardCaseResult non_finite_input(Arithmetic a) {
  HardCaseResult r;
  namespace fs = std::filesystem;
  const std::string knob = std::string("\"raster\": {\"arithmetic\": \"") + to_string(a) + "\"}, ";
  auto scene = [&](const std::string& objects) {
    return "{\"pipetrace\": 1, " + knob + "\"objects\": [\n" + objects + "\n]}";
  };
  const std::string tri = "\"faces\": [[0, 1, 2]]";
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("pipetrace-hard-cases-" + std::to_string(rd()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
  };
  write("nan.obj", "# a triangle\nv 0 0 5\nv 0 nan 5\nv 1 0 5\nf 1 2 3\n");
  write("inf.obj", "v inf 0 5\nv 0 1 5\nv 1 0 5\nf 1 2 3\n");
  struct Bad {
    std::string what, text, must_name;
  };
  const std::vector<Bad> bad = {
      {"1e999 in a vertex",
       scene("{\"vertices\": [[0, 0, 5], [0, 1e999, 5], [1, 0, 5]], " + tri + "}"),
       "objects[0].vertices[1]"},
      {"-1e999 in a child's vertex",
       scene("{\"children\": [{\"vertices\": [[0, 0, 5], [0, 1, 5], [-1e999, 0, 5]], " + tri +
             "}]}"),
       "objects[0].children[0].vertices[2]"},
      {"NaN in a vertex (not JSON)",
       scene("{\"vertices\": [[0, 0, 5],\n [0, NaN, 5], [1, 0, 5]], " + tri + "}"), "line 3"},
      {"an OBJ vertex with nan", scene("{\"mesh\": \"nan.obj\"}"), "line 3"},
      {"an OBJ vertex with inf", scene("{\"mesh\": \"inf.obj\"}"), "line 1"},
  };
  int refused = 0;
  std::string failures;
  for (const Bad& b : bad) {
    try {
      parse_scene(b.text, "hard-case.json", dir.string());
      failures += "; " + b.what + ": accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      if (msg.find(b.must_name) != std::string::npos)
        ++refused;
      else
        failures += "; " + b.what + ": the message does not name \"" + b.must_name + "\": " + msg;
    } catch (const std::exception& e) {
      failures += "; " + b.what + ": not an InputError: " + e.what();
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  r.holds = refused == int(bad.size());
  r.detail = std::to_string(refused) + " of " + std::to_string(bad.size()) +
             " refused with a message naming the place" + failures;
  r.numbers["refused"] = refused, r.numbers["cases"] = double(bad.size());
  return r;
}

// ---- The table of cases -------------------------------------------------------------------------

struct Case {
  const char* id;
  const char* property;
  HardCaseResult (*run)(Arithmetic);
};

const Case kCases[] = {
    {"watertight-fan", "fans with sub-pixel edges cover every centre of their union exactly once",
     watertight_fan},
    {"watertight-strip",
     "strips with sub-pixel edges (and a ring) cover every centre of their union exactly once",
     watertight_strip},
    {"watertight-split-quads",
     "rotated quads split on either diagonal cover the same centres, each once",
     watertight_split_quads},
    {"watertight-rotated-grid",
     "grids of quads rotated 0..90 degrees cover every centre of their union exactly once",
     watertight_rotated_grid},
    {"vertex-order", "every rotation and winding of each polygon's corners covers the same pixels",
     vertex_order},
    {"integer-shift", "shifting the scene by 4096 px shifts its coverage by exactly 4096 px",
     integer_shift},
    {"near-centre-vertices",
     "vertices within 2^-14 px of pixel centres: shared edges drawn exactly once",
     near_centre_vertices},
    {"near-plane",
     "behind the eye and across the near plane: w > 0 after clipping, D <= ze <= F, coverage as the reference",
     near_plane},
    {"huge-coordinates",
     "70000-radius fans 35000 w outside: finite after clipping, every centre covered exactly once",
     huge_coordinates},
    {"slivers-needles",
     "slivers and needles: weights in [0, 1], depths within the vertices', no Inf, no lost fragment",
     slivers_needles},
    {"zero-area", "zero-area polygons (also after snapping) draw nothing and crash nothing",
     zero_area},
    {"long-edge-drift", "an edge of slope 0.1 over 4096 scanlines covers exactly what E16 gives",
     long_edge_drift},
    {"t-junction", "cracks at a T-junction are counted, and splitting the long edge removes them",
     t_junction},
    {"non-finite-input",
     "NaN or Inf in a scene or mesh: an InputError naming the vertex, never a picture",
     non_finite_input},
};

// ---- Case 8: depth precision
// ------------------------------------------------------------------------

// Two parallel planes, tilted a little (ze = ze0 + kx xe + ky ye, about +-1.4 % of ze0 across the
// view, so the pixels sample every phase of the depth levels) and s apart along the view axis.
// They are in the right order if the nearer one owns every pixel, drawn second or first.
bool planes_in_order(double D, double F, double ze, double s, DepthFormat f) {
  const int W = 64, H = 16;
  const double a = double(W) / H, kx = 0.01 * D / a, ky = 0.0037 * D;
  auto plane = [&](double z0) {
    const double X = 2 * a * ze / D, Y = 2 * ze / D;  // twice the view at ze
    std::vector<dvec3> q;
    for (auto [x, y] : {std::pair{-X, -Y}, {X, -Y}, {X, Y}, {-X, Y}})
      q.push_back({x, y, z0 + kx * x + ky * y});
    return q;
  };
  for (int near_first = 0; near_first < 2; ++near_first) {
    Scene sc = eye_scene(W, H, D, F, Arithmetic::Exact, f);
    add_polygon(sc, plane(near_first ? ze : ze + s));
    add_polygon(sc, plane(near_first ? ze + s : ze));
    const uint32_t near_id = near_first ? 0 : 1;
    const Stages st = run_stages(sc);
    for (int32_t owner : st.depth.owner)
      if (owner < 0 || st.screen.ids[st.raster.spans[owner].polygon] != near_id) return false;
  }
  return true;
}

double predicted_separation(double D, double F, double ze, DepthFormat f) {
  const double zs = F * (1 - D / ze) / (F - D);      // E14
  const double slope = F * D / ((F - D) * ze * ze);  // dzs/dze
  double step;
  if (f == DepthFormat::Float32) {
    int e;
    std::frexp(zs, &e);  // zs = m 2^e, 1/2 <= m < 1: floats there are 2^(e-24) apart
    step = std::ldexp(1.0, e - 24);
  } else {
    step = 1.0 / (f == DepthFormat::Unorm16 ? 65535.0 : 16777215.0);
  }
  return step / slope;
}

}  // namespace

std::vector<std::string> hard_case_ids() {
  std::vector<std::string> ids;
  for (const Case& c : kCases) ids.push_back(c.id);
  return ids;
}

HardCaseResult run_hard_case(const std::string& id, Arithmetic arithmetic) {
  for (const Case& c : kCases)
    if (id == c.id) {
      HardCaseResult r = c.run(arithmetic);
      r.id = c.id, r.property = c.property;
      return r;
    }
  throw std::invalid_argument("unknown hard case \"" + id + "\"");
}

std::vector<DepthPrecisionRow> depth_precision_table() {
  std::vector<DepthPrecisionRow> rows;
  const double D = 1;
  for (DepthFormat f : {DepthFormat::Float32, DepthFormat::Unorm16, DepthFormat::Unorm24})
    for (double F : {10.0, 100.0, 1e3, 1e4, 1e5})
      for (double ze : {2.0, 10.0, 100.0}) {
        if (ze * 1.05 >= F) continue;  // both planes, tilted, must stay inside [D, F]
        DepthPrecisionRow row{f, D, F, ze, 0, predicted_separation(D, F, ze, f)};
        // Bisection between a separation that fails (0: equal depths, the first drawn wins)
        // and one that holds.
        double lo = 0, hi = row.predicted;
        while (!planes_in_order(D, F, ze, hi, f) && hi < 0.02 * ze) lo = hi, hi *= 2;
        for (int it = 0; it < 24; ++it) {
          const double mid = (lo + hi) / 2;
          (planes_in_order(D, F, ze, mid, f) ? hi : lo) = mid;
        }
        row.smallest_separation = hi;
        rows.push_back(row);
      }
  return rows;
}

}  // namespace pt
