// The pictures on the screen: the cull stage's (kept and culled faces, E9), the clip stage's
// (before and after E11-E13) and the screen stage's (E14, E15 vertices with their pixels).
#include "report/picture_context.h"

#include <map>

namespace pt {
namespace pictures {

// ---------------------------------------------------------------------------------- screen space

double screen_scale(const Scene& scene) {
  const int n = std::max(scene.width, scene.height);
  return n <= 800 ? std::min(40.0, std::floor(800.0 / n)) : 800.0 / n;
}

struct ScreenFrame {
  Mapping map;
  int w, h;
  double step;  // numbered grid lines every `step` pixels
};

ScreenFrame screen_frame(const Scene& scene) {
  const double m = screen_scale(scene);
  return {screen_mapping(scene), int(std::ceil(m * 1.5 * scene.width)),
          int(std::ceil(m * 1.5 * scene.height)), std::max(1.0, nice_step(40 / m))};
}

// The margin grey, the viewport white with a line per pixel when there is room, numbered lines
// every step pixels, and the viewport's border.
void draw_screen_scaffold(Canvas& cv, const ScreenFrame& f, const Scene& scene) {
  const double W = scene.width, H = scene.height, m = f.map.sx;
  cv.box(f.map.ox - m * W / 4, f.map.oy - m * H / 4, f.map.ox + m * W * 1.25 + 1,
         f.map.oy + m * H * 1.25 + 1, Rgb{242, 242, 242});
  cv.box(f.map.ox, f.map.oy, f.map.ox + m * W, f.map.oy + m * H, kWhite);
  if (m >= 6) {
    for (int i = 1; i < scene.width; ++i) cv.line(f.map(i, 0), f.map(i, H), Rgb{238, 238, 238});
    for (int j = 1; j < scene.height; ++j) cv.line(f.map(0, j), f.map(W, j), Rgb{238, 238, 238});
  }
  for (double k = std::ceil(-W / 4 / f.step); k * f.step <= 1.25 * W; ++k) {
    const double x = k * f.step + 0.0;
    cv.line(f.map(x, -H / 4), f.map(x, 1.25 * H), kGrid);
    cv.text(f.map(x, 0).x + 2, f.map(x, -H / 4).y + 12, fmt("%g", x), kGridText, 11);
  }
  for (double k = std::ceil(-H / 4 / f.step); k * f.step <= 1.25 * H; ++k) {
    const double y = k * f.step + 0.0;
    cv.line(f.map(-W / 4, y), f.map(1.25 * W, y), kGrid);
    if (f.map(0, y).y > kTitleH + 24)
      cv.text(f.map(-W / 4, y).x + 2, f.map(0, y).y - 2, fmt("%g", y), kGridText, 11);
  }
  cv.box(f.map.ox - 1, f.map.oy - 1, f.map.ox + m * W + 2, f.map.oy + m * H + 2, kDark, false);
}

void screen_scale_keys(const Scene& scene, const ScreenFrame& f, std::vector<Key>& keys) {
  keys.push_back(
      {Key::Note, kWhite,
       "scale: numbers are pixel x (across) and y (down, row 0 at the top), lines every " +
           fmt("%g", f.step) + " pixels; 1 image pixel = " + fmt("%.3g", f.map.sx) +
           " picture pixels"});
  keys.push_back({Key::Note, kWhite,
                  "the dark frame is the " + std::to_string(scene.width) + " x " +
                      std::to_string(scene.height) +
                      " viewport; the grey margin what lies outside it"});
}

// The centre of a polygon's projected corners (those in front of the eye).
bool screen_centre(const Context& c, const std::vector<dvec3>& p, dvec2& centre) {
  centre = dvec2(0.0);
  int n = 0;
  for (const dvec3& e : p)
    if (e.z > 0) centre += to_pixel(c, e), ++n;
  if (n) centre /= double(n);
  return n > 0;
}

void outline_projected(Canvas& cv, const Context& c, const Mapping& map,
                       const std::vector<dvec3>& p, Rgb colour, int width, bool dashed) {
  for (size_t i = 0; i < p.size(); ++i) {
    dvec2 a, b;
    if (project_edge(c, p[i], p[(i + 1) % p.size()], a, b))
      cv.line(map(a.x, a.y), map(b.x, b.y), colour, width, dashed);
  }
}

// Screen polygon k's outline, as the screen stage left it.
void outline_screen(Canvas& cv, const ScreenOut& scr, size_t k, const Mapping& map, Rgb colour,
                    int width) {
  const std::span<const uint32_t> corner = scr.corners(k);
  for (size_t i = 0; i < corner.size(); ++i) {
    const ScreenVertex &p = scr.vertices[corner[i]],
                       &q = scr.vertices[corner[(i + 1) % corner.size()]];
    cv.line(map(p.x, p.y), map(q.x, q.y), colour, width);
  }
}

size_t screen_polygons_drawn(const Context& c) {
  size_t n = 0;
  for (uint32_t id : c.s.screen.ids) n += c.drawn(id);
  return n;
}

// 03-cull/cull.png: every polygon on the screen, kept faces solid blue, culled ones dashed
// vermillion (projected although never drawn), with ids.
// "(7)": a culled polygon's id. Built by appending: GCC 12 warns wrongly (-Wrestrict, its bug
// 105329) on "(" + std::to_string(id) + ")" once inlined here.
std::string culled_label(uint32_t id) {
  std::string s = "(";
  s += std::to_string(id);
  s += ')';
  return s;
}

ojson cull_picture(const Context& c, const std::string& folder) {
  const ScreenFrame f = screen_frame(c.scene);
  const std::vector<uint32_t> ids = c.polygons();
  std::vector<bool> kept(c.s.world.topology.polygons());
  for (uint32_t id : c.s.cull.visible) kept[id] = true;
  std::vector<Key> keys = {
      {Key::Line, kFront,
       "kept: a front face (E9: Np . V > 0), or culling is off for its object; id written as 7"},
      {Key::Dashed, kCulled,
       "culled: a back face (Np . V <= 0), projected here although never drawn; id written as (7)"},
      {Key::Note, kWhite,
       "each eye-space corner projected by E10, E14, E15; an edge is drawn where it is in front of the eye (w > 0)"}};
  screen_scale_keys(c.scene, f, keys);
  if (ids.size() > size_t(kMaxLabels))
    keys.push_back(
        {Key::Note, kWhite,
         "ids left out: " + std::to_string(ids.size()) + " polygons; narrow with --polygons"});
  Canvas cv = sheet("cull: every polygon on the screen, kept (E9) or culled", f.w, f.h, keys);
  draw_screen_scaffold(cv, f, c.scene);
  const int width = outline_width(ids.size());
  for (bool front : {false, true})  // culled first, so kept faces are on top where they meet
    for (uint32_t id : ids)
      if (kept[id] == front)
        outline_projected(cv, c, f.map, c.eye_corners(id), front ? kFront : kCulled, width, !front);
  Labels labels;
  if (ids.size() <= size_t(kMaxLabels))
    for (uint32_t id : ids) {
      dvec2 m;
      if (screen_centre(c, c.eye_corners(id), m))
        labels.add(cv, f.map(m.x, m.y), kept[id] ? std::to_string(id) : culled_label(id),
                   kept[id] ? kFront : kCulled, true);
    }
  return save(
      cv, c, folder, "cull.png",
      "every polygon in screen space: kept (front) faces solid blue, culled faces dashed vermillion, with polygon ids");
}

// 04-clip/clip.png: each polygon on the screen before clipping (faded) and after (solid), the
// clipper's new vertices marked.
ojson clip_picture(const Context& c, const std::string& folder) {
  const ScreenFrame f = screen_frame(c.scene);
  std::vector<Key> keys = {
      {Key::Line, tint(object_colour(0), 35),
       "faded: before clipping, the eye-space corners projected (E10, E14, E15) where w > 0"},
      {Key::Line, object_colour(0),
       "solid: after clipping (E11-E13), what the screen stage gets; in the colour of its object"},
      {Key::Square, okabe_ito::black, "a vertex the clipper made (E13)"}};
  screen_scale_keys(c.scene, f, keys);
  object_keys(c, keys, Key::Line, "");
  Canvas cv = sheet("clip: each polygon on the screen before and after clipping", f.w, f.h, keys);
  draw_screen_scaffold(cv, f, c.scene);
  const int width = outline_width(c.polygons().size());
  for (uint32_t id : c.s.cull.visible)
    if (c.drawn(id))
      outline_projected(cv, c, f.map, c.eye_corners(id),
                        tint(object_colour(c.s.world.topology.object[id]), 35), width, false);
  const ScreenOut& scr = c.s.screen;
  const std::vector<int64_t> src = corner_sources(c);
  for (size_t k = 0; k < scr.size(); ++k)
    if (c.drawn(scr.ids[k]))
      outline_screen(cv, scr, k, f.map, object_colour(c.s.world.topology.object[scr.ids[k]]),
                     width);
  for (size_t k = 0; k < scr.size(); ++k)
    for (uint32_t i : scr.corners(k))
      if (c.drawn(scr.ids[k]) && src[i] < 0)
        cv.mark(f.map(scr.vertices[i].x, scr.vertices[i].y), 4, okabe_ito::black, false);
  return save(
      cv, c, folder, "clip.png",
      "screen-space outlines of each polygon before clipping (faded) and after (solid), new vertices marked");
}

// Each drawn screen vertex once, with its label "v12 (x, y)" (or "new (x, y)"), by position.
std::map<std::pair<double, double>, std::string> vertex_labels(const Context& c) {
  const ScreenOut& scr = c.s.screen;
  const std::vector<int64_t> src = corner_sources(c);
  std::map<std::pair<double, double>, std::string> labels;  // a fixed order: by position
  for (size_t k = 0; k < scr.size(); ++k) {
    if (!c.drawn(scr.ids[k])) continue;
    for (uint32_t i : scr.corners(k)) {
      const ScreenVertex& v = scr.vertices[i];
      if (!std::isfinite(v.x) || !std::isfinite(v.y)) continue;
      std::string& l = labels[{v.x, v.y}];
      if (!l.empty()) continue;
      char xy[64];
      std::snprintf(xy, sizeof xy, " (%.2f, %.2f)", v.x, v.y);
      l = src[i] >= 0 ? std::string("v").append(std::to_string(src[i])) : std::string("new");
      l += xy;
    }
  }
  return labels;
}

// 05-screen/screen.png: the polygons after the divide (E14) and the viewport (E15), each vertex
// labelled with its id and pixel coordinates.
ojson screen_picture(const Context& c, const std::string& folder) {
  const ScreenFrame f = screen_frame(c.scene);
  const ScreenOut& scr = c.s.screen;
  const auto labels = vertex_labels(c);
  const size_t drawn = screen_polygons_drawn(c);
  const bool write_labels = labels.size() <= size_t(kMaxVertexLabels);
  std::vector<Key> keys = {
      {Key::Dot, okabe_ito::black,
       "a vertex at its pixel position x = (xs + 1) W / 2, y = (1 - ys) H / 2 (E14, E15)"},
      {Key::Note, kWhite,
       write_labels
           ? "labels: v12 is vertex 12 of 02-eye.json, new a vertex the clipper made; (x, y) in pixels"
           : "vertex labels left out: " + std::to_string(labels.size()) +
                 " vertices; narrow with --polygons"},
      {Key::Note, kWhite, "polygon ids at their centres, in the colour of their object"}};
  screen_scale_keys(c.scene, f, keys);
  object_keys(c, keys, Key::Line, "");
  Canvas cv = sheet("screen: the polygons in pixels after the divide (E14) and the viewport (E15)",
                    f.w, f.h, keys);
  draw_screen_scaffold(cv, f, c.scene);
  for (size_t k = 0; k < scr.size(); ++k)
    if (c.drawn(scr.ids[k]))
      outline_screen(cv, scr, k, f.map, object_colour(c.s.world.topology.object[scr.ids[k]]),
                     outline_width(drawn));
  Labels placed;
  if (drawn <= size_t(kMaxLabels))
    for (size_t k = 0; k < scr.size(); ++k) {
      if (!c.drawn(scr.ids[k])) continue;
      dvec2 m(0.0);
      for (uint32_t i : scr.corners(k)) m += dvec2(scr.vertices[i].x, scr.vertices[i].y);
      m /= double(scr.corners(k).size());
      placed.add(cv, f.map(m.x, m.y), std::to_string(scr.ids[k]),
                 object_colour(c.s.world.topology.object[scr.ids[k]]), true);
    }
  for (const auto& [p, text] : labels) cv.mark(f.map(p.first, p.second), 2, okabe_ito::black, true);
  if (write_labels)
    for (const auto& [p, text] : labels)
      placed.add(cv, f.map(p.first, p.second), text, okabe_ito::black);
  return save(
      cv, c, folder, "screen.png",
      "the projected polygons in pixel coordinates, every vertex labelled with its id and (x, y)");
}

}  // namespace pictures

using namespace pictures;

Mapping screen_mapping(const Scene& scene) {
  const double m = screen_scale(scene);
  return {kPad + m * scene.width / 4.0, kTitleH + m * scene.height / 4.0, m, m};
}

}  // namespace pt
