// The pictures on the pixel grid: the raster stage's spans (E16, E17), its --window close-up,
// and the depth stage's owners and losing fragments (E18, E19).
#include "report/picture_context.h"

namespace pt {
namespace pictures {

// ---------------------------------------------------------------------------------- pixel grids

int raster_scale(const Scene& scene) {
  return std::clamp(1024 / std::max(scene.width, scene.height), 1, 48);
}

// Cell pictures keep a gutter left of and above the cells for the pixel numbers.
constexpr int kGutterX = 34, kGutterY = 16;

// A cell picture's sheet: the cells of area `a` at m picture pixels each, and the gutters.
Canvas cell_sheet(const std::string& title, const Area& a, int m, const std::vector<Key>& keys) {
  return sheet(title, kGutterX + m * (a.x1 - a.x0), kGutterY + m * (a.y1 - a.y0), keys);
}

// Pixel column numbers above the cells and row numbers left of them, every `step` pixels;
// then drawing is clipped to the cells.
void number_cells(Canvas& cv, const Mapping& map, const Area& a, int m) {
  const int step = std::max(1, int(nice_step(36.0 / m)));
  for (int i = (a.x0 + step - 1) / step * step; i < a.x1; i += step)
    cv.text(map(i + 0.5, a.y0).x, map(i, a.y0).y - 4, std::to_string(i), kGridText, 10,
            AlignX::Center);
  for (int j = (a.y0 + step - 1) / step * step; j < a.y1; j += step)
    cv.text(map(a.x0, j).x - 4, map(a.x0, j + 0.5).y + 4, std::to_string(j), kGridText, 10,
            AlignX::Right);
  const dvec2 p = map(a.x0, a.y0);
  cv.clip(int(p.x), int(p.y), m * (a.x1 - a.x0), m * (a.y1 - a.y0));
}

void cell_grid(Canvas& cv, const Mapping& map, const Area& a, int m) {
  if (m < 4) return;
  for (int i = a.x0 + 1; i < a.x1; ++i) cv.line(map(i, a.y0), map(i, a.y1), kGrid);
  for (int j = a.y0 + 1; j < a.y1; ++j) cv.line(map(a.x0, j), map(a.x1, j), kGrid);
}

// The spans over the pixel grid: covered cells tinted with their polygon's colour (later
// polygons over earlier), each span a bar along its scanline's centre y + 1/2 from xstart to
// xend (E16) with ticks at both ends, and the pixel centres as dots (E17: a pixel is covered iff
// xstart <= i + 1/2 < xend). With `numbers`, each bar's xstart and xend are written above it.
void draw_spans(Canvas& cv, const Context& c, const Mapping& map, const Area& a, int m,
                bool numbers) {
  const RasterOut& r = c.s.raster;
  auto drawn = [&](const Span& s) {
    return c.drawn(c.s.screen.ids[s.polygon]) && s.y >= a.y0 && s.y < a.y1 && s.last >= a.x0 &&
           s.first < a.x1;
  };
  for (const Span& s : r.spans)
    if (drawn(s))
      cv.box(map(s.first, 0).x, map(0, s.y).y, map(s.last + 1, 0).x, map(0, s.y + 1).y,
             tint(polygon_colour(s.polygon), 45));
  cell_grid(cv, map, a, m);
  // spans numbered so far on each row: their numbers take turns above and below
  std::map<int32_t, int> on_row;
  for (const Span& s : r.spans) {
    if (!drawn(s)) continue;
    const Rgb colour = polygon_colour(s.polygon);
    const double y = std::floor(map(0, s.y + 0.5).y), tick = std::max(1.0, m / 4.0);
    const double xa = std::floor(map(s.xa, 0).x), xb = std::floor(map(s.xb, 0).x);
    cv.line({xa, y}, {xb, y}, colour, m >= 8 ? 2 : 1);
    cv.line({xa, y - tick}, {xa, y + tick}, colour, m >= 8 ? 2 : 1);
    cv.line({xb, y - tick}, {xb, y + tick}, colour, m >= 8 ? 2 : 1);
    if (!numbers) continue;
    const int turn = on_row[s.y]++;
    const double ty = turn % 2 ? y + tick + 11 + 12 * (turn / 2) : y - tick - 2 - 12 * (turn / 2);
    cv.text(std::max(xa, map(a.x0, 0).x) + 2, ty, fmt("%.4g", s.xa) + " .. " + fmt("%.4g", s.xb),
            colour, 11);
  }
  if (m >= 6)
    for (int j = a.y0; j < a.y1; ++j)
      for (int i = a.x0; i < a.x1; ++i)
        cv.mark(map(i + 0.5, j + 0.5), m >= 12 ? 1 : 0, kDark, true);
}

std::vector<Key> raster_keys(int m) {
  return {
      {Key::Cell, tint(polygon_colour(0), 45),
       "a covered pixel, tinted with its polygon's colour (by its place in draw order; later polygons over earlier)"},
      {Key::Line, polygon_colour(0),
       "a span: from xstart to xend on its scanline's centre y = j + 1/2 (E16), ticks at both ends"},
      {Key::Dot, kDark,
       "a pixel centre (i + 1/2, j + 1/2): covered iff xstart <= i + 1/2 < xend (E17)"},
      {Key::Note, kWhite,
       "scale: 1 image pixel = " + std::to_string(m) + " x " + std::to_string(m) +
           " picture pixels; numbers are pixel columns and rows"}};
}

// The polygon ids at the middle span of each polygon, when there are few enough.
void span_ids(Canvas& cv, const Context& c, const Mapping& map, const Area& a) {
  const RasterOut& r = c.s.raster;
  size_t shown = 0;
  for (size_t k = 0; k < c.s.screen.size(); ++k) shown += c.drawn(c.s.screen.ids[k]);
  if (shown > size_t(kMaxLabels)) return;
  for (size_t k = 0; k < c.s.screen.size(); ++k) {
    if (!c.drawn(c.s.screen.ids[k]) || r.offsets[k] == r.offsets[k + 1]) continue;
    const Span& s = r.spans[(r.offsets[k] + r.offsets[k + 1]) / 2];
    if (s.y < a.y0 || s.y >= a.y1) continue;
    cv.label(map((s.first + s.last + 1) / 2.0, s.y + 0.5) + dvec2(0, -map.sy / 2),
             std::to_string(c.s.screen.ids[k]), polygon_colour(uint32_t(k)));
  }
}

// 06-raster/raster.png: every span of the frame over its magnified pixel grid.
ojson raster_picture(const Context& c, const std::string& folder) {
  const Mapping map = raster_mapping(c.scene);
  const int m = int(map.sx);
  const Area a{0, 0, c.scene.width, c.scene.height};
  std::vector<Key> keys = raster_keys(m);
  if (c.filter.window)
    keys.push_back({Key::Dashed, okabe_ito::black,
                    "the trace's pixel window (--window), drawn closer in window.png"});
  Canvas cv = cell_sheet("raster: the spans (E16, E17) over the pixel grid", a, m, keys);
  number_cells(cv, map, a, m);
  draw_spans(cv, c, map, a, m, false);
  span_ids(cv, c, map, a);
  if (c.filter.window) {
    const auto& w = *c.filter.window;
    const dvec2 p0 = map(w[0], w[1]), p1 = map(w[2], w[3]);
    const dvec2 corners[4] = {p0, {p1.x, p0.y}, p1, {p0.x, p1.y}};
    for (int k = 0; k < 4; ++k)
      cv.line(corners[k], corners[(k + 1) % 4], okabe_ito::black, 2, true);
  }
  return save(
      cv, c, folder, "raster.png",
      "the spans over the magnified pixel grid: covered pixels filled, each span a bar from xstart to xend, pixel centres as dots");
}

// The trace's window, cut to the image; false when nothing of it is inside.
bool window_area(const Context& c, Area& a) {
  if (!c.filter.window) return false;
  const auto& w = *c.filter.window;
  a = {std::max(0, w[0]), std::max(0, w[1]), std::min(c.scene.width, w[2]),
       std::min(c.scene.height, w[3])};
  return a.x1 > a.x0 && a.y1 > a.y0;
}

// 06-raster/window.png: the same, closer, for the trace's pixel window, with xstart and xend.
ojson window_picture(const Context& c, const std::string& folder, const Area& a) {
  const Mapping map = window_mapping({a.x0, a.y0, a.x1, a.y1});
  const int m = int(map.sx);
  std::vector<Key> keys = raster_keys(m);
  const bool numbers = m >= 24;
  if (numbers)
    keys.push_back({Key::Note, kWhite,
                    "beside each bar (above or below it, in turn): its xstart .. xend, in pixels"});
  Canvas cv = cell_sheet("raster: the spans in the pixel window " + std::to_string(a.x0) + "," +
                             std::to_string(a.y0) + " to " + std::to_string(a.x1) + "," +
                             std::to_string(a.y1) + " (--window)",
                         a, m, keys);
  number_cells(cv, map, a, m);
  draw_spans(cv, c, map, a, m, numbers);
  return save(cv, c, folder, "window.png",
              "the spans in the trace's pixel window, closer, with each span's xstart and xend");
}

// 07-depth/depth-test.png: which polygon won each pixel in the z-buffer (E19), and where a
// fragment lost: "/" where the winner overwrote an earlier, farther fragment, "\" where a later
// fragment was farther and was rejected. Fragments before the winner that were themselves
// rejected on arrival show as "/" too: the winner still overwrote what was there.
ojson depth_picture(const Context& c, const std::string& folder) {
  const Mapping map = raster_mapping(c.scene);
  const int m = int(map.sx), W = c.scene.width, H = c.scene.height;
  const DepthOut& d = c.s.depth;
  const RasterOut& r = c.s.raster;
  std::vector<float> cells(size_t(W) * H * 3, 1.0f);
  // bit 1: an earlier fragment lost, bit 2: a later one
  std::vector<uint8_t> lost(size_t(W) * H, 0);
  for (uint32_t si = 0; si < r.spans.size(); ++si) {
    const Span& s = r.spans[si];
    if (!c.drawn(c.s.screen.ids[s.polygon])) continue;
    for (int32_t i = s.first; i <= s.last; ++i) {
      const size_t p = size_t(s.y) * W + i;
      const int32_t owner = d.owner[p];
      if (owner >= 0 && uint32_t(owner) != si) lost[p] |= uint32_t(owner) > si ? 1 : 2;
      if (owner < 0) lost[p] |= 2;  // rejected against the cleared buffer (z >= 1)
    }
  }
  for (size_t p = 0; p < d.owner.size(); ++p) {
    if (d.owner[p] < 0) continue;
    const uint32_t k = r.spans[size_t(d.owner[p])].polygon;
    const Rgb col = c.drawn(c.s.screen.ids[k]) ? tint(polygon_colour(k), 75) : Rgb{225, 225, 225};
    cells[3 * p] = col.r / 255.0f, cells[3 * p + 1] = col.g / 255.0f,
              cells[3 * p + 2] = col.b / 255.0f;
  }
  const std::vector<Key> keys = {
      {Key::Cell, tint(polygon_colour(0), 75),
       "the polygon that owns the pixel: its fragment was nearest (E19: kept iff z < Z); colours by draw order"},
      {Key::Slash, okabe_ito::black,
       "the owner came later and overwrote an earlier, farther fragment (z < Z)"},
      {Key::Backslash, okabe_ito::black, "a later fragment was farther (z >= Z) and was rejected"},
      {Key::Cross, okabe_ito::black, "both at one pixel"},
      {Key::Note, kWhite,
       c.plan.depth_test
           ? "white: no polygon; grey: a polygon --polygons leaves out"
           : "the plan left the depth test (E19) out (culling alone decides): the last fragment wins"},
      {Key::Note, kWhite,
       "scale: 1 image pixel = " + std::to_string(m) + " x " + std::to_string(m) +
           " picture pixels"}};
  const Area a{0, 0, W, H};
  Canvas cv =
      cell_sheet("depth: where each polygon won and lost the depth test (E18, E19)", a, m, keys);
  number_cells(cv, map, a, m);
  cv.image(int(map.ox), int(map.oy), W, H, cells, m);
  cell_grid(cv, map, a, m);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const uint8_t l = lost[size_t(j) * W + i];
      if (l & 1)
        cv.line(map(i + 0.15, j + 0.85), map(i + 0.85, j + 0.15), okabe_ito::black,
                m >= 12 ? 2 : 1);
      if (l & 2)
        cv.line(map(i + 0.15, j + 0.15), map(i + 0.85, j + 0.85), okabe_ito::black,
                m >= 12 ? 2 : 1);
    }
  span_ids(cv, c, map, a);
  return save(
      cv, c, folder, "depth-test.png",
      "each pixel coloured by the polygon that won it in the z-buffer; / where the winner overwrote a farther fragment, \\ where a later fragment was rejected");
}

}  // namespace pictures

using namespace pictures;

Mapping raster_mapping(const Scene& scene) {
  const double m = raster_scale(scene);
  return {double(kPad + kGutterX), double(kTitleH + kGutterY), m, m};
}

Mapping window_mapping(const std::array<int, 4>& w) {
  const double m = std::clamp(900 / std::max(w[2] - w[0], w[3] - w[1]), 1, 96);
  return {kPad + kGutterX - m * w[0], kTitleH + kGutterY - m * w[1], m, m};
}

}  // namespace pt
