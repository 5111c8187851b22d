// Scan conversion (E16, E17): exact pixel sets worked by hand, and a brute-force cross-check
// against an independent point-in-polygon test at pixel centres in exact integer arithmetic.
#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "pipeline/stages.h"

using namespace pt;

namespace {

using Pixel = std::pair<int, int>;  // (i, j): column, row
using PixelSet = std::set<Pixel>;
struct Pt {
  double x, y;
};

Scene image(int w, int h) {
  Scene s;
  s.width = w, s.height = h;
  return s;
}

ScreenOut screen_of(const std::vector<std::vector<Pt>>& polys) {
  ScreenOut out;
  for (uint32_t k = 0; k < polys.size(); ++k) {
    for (const Pt& p : polys[k]) out.vertices.push_back({p.x, p.y, 0.5, 1.0});
    out.close(k);
  }
  return out;
}

// Runs raster_stage and returns every polygon's pixels; `twice` counts pixels a polygon's own
// spans cover more than once (one span per row per polygon, so it should stay 0).
std::vector<PixelSet> raster(int w, int h, const std::vector<std::vector<Pt>>& polys,
                             int* twice = nullptr) {
  const ScreenOut screen = screen_of(polys);
  const RasterOut r = raster_stage(image(w, h), screen, nullptr);
  std::vector<PixelSet> sets(polys.size());
  int dup = 0;
  REQUIRE(r.offsets.size() == polys.size() + 1);
  for (uint32_t k = 0; k < polys.size(); ++k)
    for (uint32_t si : r.spans_of(k)) {
      const Span& s = r.spans[si];
      CHECK(s.polygon == k);
      for (int i = s.first; i <= s.last; ++i) dup += !sets[k].insert({i, s.y}).second;
    }
  if (twice) *twice = dup;
  return sets;
}

PixelSet raster1(int w, int h, const std::vector<Pt>& poly) {
  int twice = 0;
  PixelSet s = raster(w, h, {poly}, &twice)[0];
  CHECK(twice == 0);
  return s;
}

std::string show(const PixelSet& s) {
  std::ostringstream os;
  for (const Pixel& p : s) os << "(" << p.first << "," << p.second << ") ";
  return os.str();
}

// ---- The independent test: edge functions in exact integers, in 1/256 pixel units ---------
//
// A convex polygon with positive signed area in pixel coordinates (y down, clockwise on screen);
// for an edge a -> b, E(p) = (b.x - a.x)(p.y - a.y) - (b.y - a.y)(p.x - a.x) is > 0 inside.
// A pixel centre exactly on an edge's line (E = 0) is inside only if the edge is a left edge
// (it runs up the screen, b.y < a.y) or a top edge (horizontal, running right, with the polygon
// below it): the top-left rule. This is the edge-function form of E17, not its scanline form.
struct IPt {
  int64_t x, y;
};

long g_ties = 0;  // how often a pixel centre fell exactly on an edge's line (E = 0)

bool covers(std::vector<IPt> v, int i, int j) {
  int64_t area2 = 0;
  for (size_t k = 0; k < v.size(); ++k)
    area2 += v[k].x * v[(k + 1) % v.size()].y - v[(k + 1) % v.size()].x * v[k].y;
  if (area2 == 0) return false;
  if (area2 < 0) std::reverse(v.begin(), v.end());
  const int64_t px = 256 * int64_t(i) + 128, py = 256 * int64_t(j) + 128;
  for (size_t k = 0; k < v.size(); ++k) {
    const IPt a = v[k], b = v[(k + 1) % v.size()];
    const int64_t e = (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
    if (e > 0) continue;
    if (e < 0) return false;
    ++g_ties;
    const bool left = b.y < a.y, top = b.y == a.y && b.x > a.x;
    if (!left && !top) return false;
  }
  return true;
}

PixelSet brute(int w, int h, const std::vector<IPt>& v) {
  PixelSet s;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      if (covers(v, i, j)) s.insert({i, j});
  return s;
}

std::vector<Pt> to_pixels(const std::vector<IPt>& v) {
  std::vector<Pt> p;
  for (const IPt& q : v) p.push_back({double(q.x) / 256, double(q.y) / 256});
  return p;
}

std::vector<IPt> to_sub(const std::vector<Pt>& v) {  // exact for coordinates on the 1/256 grid
  std::vector<IPt> p;
  for (const Pt& q : v) p.push_back({int64_t(q.x * 256), int64_t(q.y * 256)});
  return p;
}

int64_t cross(IPt o, IPt a, IPt b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// Hand-worked pixel sets.

TEST_CASE("E17: pixel centres on a left edge are drawn, on a right edge are not") {
  // (1.5,0.5) -> (5.5,4.5) -> (1.5,4.5): left edge x = 1.5 (through centres of column 1), right
  // edge x = 1.5 + (y - 0.5) = y + 1 (through the centre of column j+1 on row j), bottom y = 4.5.
  // E16 on row j (y = j + 1/2): xstart = 1.5, xend = j + 1.5; E17: xstart <= i + 1/2 < xend.
  //   j = 0: [1.5, 1.5) empty (the top vertex itself is not drawn)
  //   j = 1: [1.5, 2.5) -> i = 1            j = 2: [1.5, 3.5) -> i = 1, 2
  //   j = 3: [1.5, 4.5) -> i = 1, 2, 3      j = 4: y = 4.5 = y2 of both edges: not owned
  const PixelSet want = {{1, 1}, {1, 2}, {2, 2}, {1, 3}, {2, 3}, {3, 3}};
  const PixelSet got = raster1(8, 8, {{1.5, 0.5}, {5.5, 4.5}, {1.5, 4.5}});
  INFO(show(got));
  CHECK(got == want);
  // the oracle agrees with the hand work
  CHECK(brute(8, 8, to_sub({{1.5, 0.5}, {5.5, 4.5}, {1.5, 4.5}})) == want);
}

TEST_CASE("E17: the pixel set does not depend on the winding on screen") {
  const PixelSet want = {{1, 1}, {1, 2}, {2, 2}, {1, 3}, {2, 3}, {3, 3}};
  CHECK(raster1(8, 8, {{1.5, 4.5}, {5.5, 4.5}, {1.5, 0.5}}) == want);  // counter-clockwise
  CHECK(raster1(8, 8, {{5.5, 4.5}, {1.5, 4.5}, {1.5, 0.5}}) == want);  // clockwise, other start
}

TEST_CASE("E17: a horizontal top edge through pixel centres is drawn") {
  // (0.5,0.5) -> (4.5,0.5) -> (0.5,4.5): top y = 0.5, left x = 0.5, right x = 5 - y.
  //   j = 0: [0.5, 4.5) -> i = 0..3     j = 1: [0.5, 3.5) -> 0..2
  //   j = 2: [0.5, 2.5) -> 0, 1         j = 3: [0.5, 1.5) -> 0        j = 4: not owned
  PixelSet want;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4 - j; ++i) want.insert({i, j});
  REQUIRE(want.size() == 10);
  const PixelSet got = raster1(8, 8, {{0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5}});
  INFO(show(got));
  CHECK(got == want);
  CHECK(brute(8, 8, to_sub({{0.5, 0.5}, {4.5, 0.5}, {0.5, 4.5}})) == want);
}

TEST_CASE("E17: a horizontal bottom edge through pixel centres is not drawn") {
  // (0.5,0.5) -> (4.5,4.5) -> (0.5,4.5): left x = 0.5, right x = y, bottom y = 4.5.
  //   j = 0: [0.5, 0.5) empty   j = 1: [0.5, 1.5) -> 0   j = 2: -> 0, 1   j = 3: -> 0, 1, 2
  //   j = 4 (y = 4.5, the bottom edge): not owned by either edge
  const PixelSet want = {{0, 1}, {0, 2}, {1, 2}, {0, 3}, {1, 3}, {2, 3}};
  const PixelSet got = raster1(8, 8, {{0.5, 0.5}, {4.5, 4.5}, {0.5, 4.5}});
  INFO(show(got));
  CHECK(got == want);
  CHECK(brute(8, 8, to_sub({{0.5, 0.5}, {4.5, 4.5}, {0.5, 4.5}})) == want);
}

TEST_CASE("E17: a rectangle on pixel centres keeps its top row and left column only") {
  // [0.5, 4.5] x [0.5, 2.5]: rows y = 0.5, 1.5 are owned (2.5 is the bottom), columns
  // 0.5 <= i + 1/2 < 4.5 -> i = 0..3: 2 x 4 = 8 pixels.
  PixelSet want;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) want.insert({i, j});
  CHECK(raster1(8, 8, {{0.5, 0.5}, {4.5, 0.5}, {4.5, 2.5}, {0.5, 2.5}}) == want);
  CHECK(brute(8, 8, to_sub({{0.5, 0.5}, {4.5, 0.5}, {4.5, 2.5}, {0.5, 2.5}})) == want);
}

TEST_CASE("E17: a 3x3 square split on its diagonal gives 6 + 3 pixels, none twice") {
  // Square [0,3] x [0,3], diagonal (0,0)-(3,3) passes through the centres (k+1/2, k+1/2).
  // Upper triangle U = (0,0),(3,0),(3,3): on row j its span is [j + 1/2, 3): the diagonal is its
  // LEFT edge, so the centre i = j is drawn: U = {i >= j} = 6 pixels.
  // Lower triangle L = (0,0),(3,3),(0,3): span [0, j + 1/2): the diagonal is its RIGHT edge,
  // i = j is not drawn: L = {i < j} = 3 pixels.
  int twice = 0;
  const std::vector<PixelSet> got =
      raster(3, 3, {{{0, 0}, {3, 0}, {3, 3}}, {{0, 0}, {3, 3}, {0, 3}}}, &twice);
  CHECK(twice == 0);
  PixelSet upper, lower;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) (i >= j ? upper : lower).insert({i, j});
  CHECK(got[0] == upper);
  CHECK(got[1] == lower);
  // the oracle agrees with the hand work
  CHECK(brute(3, 3, to_sub({{0, 0}, {3, 0}, {3, 3}})) == upper);
  CHECK(brute(3, 3, to_sub({{0, 0}, {3, 3}, {0, 3}})) == lower);
  CHECK(got[0].size() == 6);
  CHECK(got[1].size() == 3);
  std::map<Pixel, int> count;
  for (const PixelSet& s : got)
    for (const Pixel& p : s) ++count[p];
  CHECK(count.size() == 9);
  for (const auto& [p, n] : count) CHECK(n == 1);
}

TEST_CASE("E17: the same square split on the other diagonal also covers each pixel once") {
  // Diagonal (3,0)-(0,3): x = 3 - y; at y = j + 1/2 the line is at x = 2.5 - j, the centre of
  // i = 2 - j. Upper-left (0,0),(3,0),(0,3): span [0, 2.5 - j): i < 2 - j, 3 pixels.
  // Lower-right (3,0),(3,3),(0,3): span [2.5 - j, 3): i >= 2 - j, 6 pixels.
  const std::vector<PixelSet> got =
      raster(3, 3, {{{0, 0}, {3, 0}, {0, 3}}, {{3, 0}, {3, 3}, {0, 3}}});
  PixelSet ul, lr;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) (i < 2 - j ? ul : lr).insert({i, j});
  CHECK(got[0] == ul);
  CHECK(got[1] == lr);
}

TEST_CASE("E16: a sloped edge's x on a scanline is x1 + (y - y1)(x2 - x1)/(y2 - y1)") {
  // (1,0) -> (7,3) -> (1,6), 8 x 6. Upper edge x = 1 + 2y (y < 3), lower x = 7 - 2(y - 3).
  // Row 0 (y = 0.5): [1, 2) -> i = 1 (centre 1.5); row 1 (1.5): [1, 4) -> 1..3 (centres 1.5..3.5);
  // row 2 (2.5): [1, 6) -> 1..5; row 3 (3.5): [1, 6) -> 1..5; row 4 (4.5): [1, 4) -> 1..3;
  // row 5 (5.5): [1, 2) -> 1.
  const ScreenOut screen = screen_of({{{1, 0}, {7, 3}, {1, 6}}});
  const RasterOut r = raster_stage(image(8, 6), screen, nullptr);
  REQUIRE(r.spans.size() == 6);
  const int last[6] = {1, 3, 5, 5, 3, 1};
  const double xb[6] = {2, 4, 6, 6, 4, 2};
  for (int j = 0; j < 6; ++j) {
    CAPTURE(j);
    CHECK(r.spans[j].y == j);
    CHECK(r.spans[j].first == 1);
    CHECK(r.spans[j].last == last[j]);
    CHECK(r.spans[j].xa == doctest::Approx(1.0));
    CHECK(r.spans[j].xb == doctest::Approx(xb[j]));
  }
}

TEST_CASE("E17: vertices are snapped to the nearest 1/256 pixel, ties to even") {
  // x = 1.5 + 1/512 is halfway between 1.5 and 1.5 + 1/256; 256 x = 384.5 -> 384 (even).
  // So the left edge is exactly x = 1.5 and the centres of column 1 are drawn.
  const double d = 1.0 / 512;
  const PixelSet got = raster1(8, 8, {{1.5 + d, 0.5}, {5.5, 4.5}, {1.5 + d, 4.5}});
  CHECK(got.count({1, 3}) == 1);
  // 256 x = 385.5 -> 386 (even): the edge moves right of the centres, column 1 is empty.
  const PixelSet moved = raster1(8, 8, {{1.5 + 3 * d, 0.5}, {5.5, 4.5}, {1.5 + 3 * d, 4.5}});
  CHECK(moved.count({1, 3}) == 0);
  CHECK(moved.count({2, 3}) == 1);
}

// ---------------------------------------------------------------------------------------------
// Brute-force cross-checks.

TEST_CASE("E17: random triangles on the 1/256 grid match the integer edge-function test") {
  const int W = 16, H = 12;
  std::mt19937 rng(20240611u);  // fixed seed; raw mt19937 output is the same everywhere
  int checked = 0, tie_heavy = 0;
  g_ties = 0;
  for (int n = 0; n < 600; ++n) {
    // Half on the fine 1/256 grid, half on the half-pixel grid, where centres land on edges.
    const bool coarse = n % 2;
    auto coord = [&](int side) {
      return coarse ? int64_t(128 * (rng() % (2 * side + 1))) : int64_t(rng() % (256 * side + 1));
    };
    std::vector<IPt> v;
    for (int k = 0; k < 3; ++k) {
      const int64_t x = coord(W), y = coord(H);
      v.push_back({x, y});
    }
    if (cross(v[0], v[1], v[2]) == 0) continue;
    ++checked, tie_heavy += coarse;
    const PixelSet want = brute(W, H, v);
    const PixelSet got = raster1(W, H, to_pixels(v));
    INFO("triangle (" << v[0].x << "," << v[0].y << ") (" << v[1].x << "," << v[1].y << ") ("
                      << v[2].x << "," << v[2].y << ") in 1/256 px");
    INFO("got  " << show(got));
    INFO("want " << show(want));
    CHECK(got == want);
  }
  CHECK(checked > 500);
  CHECK(tie_heavy > 250);
  CHECK(g_ties > 300);  // the half-pixel grid really puts centres on edges
}

TEST_CASE("E17: random convex quads match the integer edge-function test") {
  const int W = 16, H = 12;
  std::mt19937 rng(77u);
  int checked = 0;
  for (int n = 0; n < 400 && checked < 200; ++n) {
    std::vector<IPt> v;
    for (int k = 0; k < 4; ++k)
      v.push_back({int64_t(128 * (rng() % (2 * W + 1))), int64_t(128 * (rng() % (2 * H + 1)))});
    bool pos = true, neg = true;  // strictly convex, either winding
    for (int k = 0; k < 4; ++k) {
      const int64_t c = cross(v[k], v[(k + 1) % 4], v[(k + 2) % 4]);
      pos &= c > 0, neg &= c < 0;
    }
    if (!pos && !neg) continue;
    ++checked;
    INFO("quad (" << v[0].x << "," << v[0].y << ") (" << v[1].x << "," << v[1].y << ") (" << v[2].x
                  << "," << v[2].y << ") (" << v[3].x << "," << v[3].y << ")");
    CHECK(raster1(W, H, to_pixels(v)) == brute(W, H, v));
  }
  CHECK(checked >= 50);
}

namespace {

// Splits the convex quad a,b,c,d on its diagonal a-c (or b-d) and checks that the two triangles
// never share a pixel and together cover exactly the quad's pixels by the brute-force test.
void check_split(int W, int H, const std::vector<IPt>& q, bool other_diagonal, bool flip_second) {
  const IPt a = other_diagonal ? q[1] : q[0], b = other_diagonal ? q[2] : q[1],
            c = other_diagonal ? q[3] : q[2], d = other_diagonal ? q[0] : q[3];
  std::vector<IPt> t1 = {a, b, c}, t2 = {a, c, d};
  if (flip_second) t2 = {d, c, a};
  const std::vector<PixelSet> got = raster(W, H, {to_pixels(t1), to_pixels(t2)});
  INFO("quad (" << q[0].x << "," << q[0].y << ") (" << q[1].x << "," << q[1].y << ") (" << q[2].x
                << "," << q[2].y << ") (" << q[3].x << "," << q[3].y << ") diagonal "
                << (other_diagonal ? "b-d" : "a-c"));
  PixelSet both, uni = got[0];
  for (const Pixel& p : got[1])
    if (!uni.insert(p).second) both.insert(p);
  INFO("drawn twice: " << show(both));
  CHECK(both.empty());
  const PixelSet want = brute(W, H, q);
  INFO("union " << show(uni));
  INFO("quad  " << show(want));
  CHECK(uni == want);
}

IPt px(double x, double y) { return {int64_t(x * 256), int64_t(y * 256)}; }

}  // namespace

TEST_CASE("E17: two triangles sharing an edge cover each pixel once, in several orientations") {
  const int W = 12, H = 12;
  const std::vector<std::vector<IPt>> quads = {
      {px(0, 0), px(6, 0), px(6, 6), px(0, 6)},  // axis square on pixel corners
      // on centres: every edge through centres
      {px(0.5, 0.5), px(6.5, 0.5), px(6.5, 6.5), px(0.5, 6.5)},
      // diamond: vertical / horizontal split on centres
      {px(5.5, 0.5), px(10.5, 5.5), px(5.5, 10.5), px(0.5, 5.5)},
      {px(1.5, 1.5), px(9.5, 3.5), px(10.5, 10.5), px(2.5, 7.5)},  // skewed, centres on edges
      {px(2, 0.5), px(10, 2.5), px(8, 10.5), px(0.5, 8.5)},
      {px(0.5, 3.5), px(11.5, 3.5), px(11.5, 5.5), px(0.5, 5.5)},  // long thin, shallow diagonal
      {px(3.5, 0.5), px(5.5, 0.5), px(5.5, 11.5), px(3.5, 11.5)},  // tall thin, steep diagonal
      {{301, 77}, {2900, 400}, {2500, 2999}, {100, 1800}},         // on the 1/256 grid
  };
  for (const auto& q : quads)
    for (bool other : {false, true})
      for (bool flip : {false, true}) check_split(W, H, q, other, flip);
}

TEST_CASE("E17: random convex quads split on a diagonal cover each pixel once") {
  const int W = 16, H = 12;
  std::mt19937 rng(4242u);
  int checked = 0;
  for (int n = 0; n < 600 && checked < 150; ++n) {
    const bool coarse = n % 2;
    auto cx = [&](int side) {
      return coarse ? int64_t(128 * (rng() % (2 * side + 1))) : int64_t(rng() % (256 * side + 1));
    };
    std::vector<IPt> v;
    for (int k = 0; k < 4; ++k) {
      const int64_t x = cx(W), y = cx(H);
      v.push_back({x, y});
    }
    bool pos = true, neg = true;
    for (int k = 0; k < 4; ++k) {
      const int64_t c = cross(v[k], v[(k + 1) % 4], v[(k + 2) % 4]);
      pos &= c > 0, neg &= c < 0;
    }
    if (!pos && !neg) continue;
    ++checked;
    check_split(W, H, v, n % 3 == 0, n % 4 == 1);
  }
  CHECK(checked >= 50);
}

TEST_CASE(
    "E17: a fan of triangles around a shared vertex on a pixel centre covers it exactly once") {
  // Six triangles around (4.5, 4.5), the centre of pixel (4,4), tiling a hexagon.
  const IPt c = px(4.5, 4.5);
  const std::vector<IPt> ring = {px(4.5, 0.5), px(8.5, 2.5), px(8.5, 6.5),
                                 px(4.5, 8.5), px(0.5, 6.5), px(0.5, 2.5)};
  std::vector<std::vector<Pt>> tris;
  for (size_t k = 0; k < ring.size(); ++k)
    tris.push_back(to_pixels({c, ring[k], ring[(k + 1) % ring.size()]}));
  const std::vector<PixelSet> got = raster(10, 10, tris);
  std::map<Pixel, int> count;
  for (const PixelSet& s : got)
    for (const Pixel& p : s) ++count[p];
  CHECK(count[{4, 4}] == 1);
  PixelSet uni;
  for (const auto& entry : count) {
    const Pixel& p = entry.first;
    const int n = entry.second;
    CAPTURE(p.first);
    CAPTURE(p.second);
    CHECK(n == 1);
    uni.insert(p);
  }
  CHECK(uni == brute(10, 10, ring));
}
