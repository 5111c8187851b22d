// The eye stage's pictures (02-eye/top.png, side.png) and the clip stage's in eye space: the
// scene seen from above and from the side, with the frustum of E10 to scale.
#include "report/picture_context.h"

namespace pt {
namespace pictures {

// ---------------------------------------------------------------------------------- eye space

constexpr double kEyeArea = 760;  // the longer side of an eye-space drawing, in picture pixels

struct EyeFrame {
  EyeAxis axis;
  Mapping map;
  int w = 0, h = 0;
  double zmin = 0, zmax = 0, lat = 0;  // depth and lateral extent shown (lateral: -lat .. lat)
  double slope = 0;                    // the frustum's edges: lateral = +/- slope z
  bool far_shown = false;
  double step = 1;  // grid step, eye-space units
  // A point of eye space in the picture, from its depth z and its lateral x (top) or y (side).
  dvec2 at(double z, double lateral) const {
    return axis == EyeAxis::Top ? map(lateral, z) : map(z, lateral);
  }
  dvec2 at(const dvec3& e) const { return at(e.z, axis == EyeAxis::Top ? e.x : e.y); }
};

EyeFrame eye_frame(const Scene& scene, const StageOutputs& s, const TraceFilter& filter,
                   EyeAxis axis) {
  const Camera& cam = scene.camera;
  EyeFrame f;
  f.axis = axis;
  // E10's view volume: x from -h a to h a and y from -h to h on the view plane z = D.
  f.slope = cam.h / cam.D * (axis == EyeAxis::Top ? double(scene.width) / scene.height : 1.0);
  double zmin = 0, zmax = cam.D, lat = 0;
  const Topology& t = s.world.topology;
  for (uint32_t id = 0; id < t.polygons(); ++id) {
    if (filter.polygons && !filter.polygons->count(id)) continue;
    for (uint32_t v : t.corners(id)) {
      const dvec3& e = s.eye.positions[v];
      const double l = std::abs(axis == EyeAxis::Top ? e.x : e.y);
      if (!(std::abs(e.z) < 1e12) || !(l < 1e12)) continue;  // drawn, clipped, but not fitted
      zmin = std::min(zmin, e.z), zmax = std::max(zmax, e.z), lat = std::max(lat, l);
    }
  }
  f.far_shown = cam.F <= 1.5 * zmax;
  if (f.far_shown) zmax = std::max(zmax, cam.F);
  lat = std::max(lat, f.slope * zmax);
  const double pz = 0.05 * (zmax - zmin);
  f.zmin = zmin - pz, f.zmax = zmax + pz, f.lat = lat * 1.05;
  double sc = 1, u = 1, v = 1;
  // and room behind the eye for its label: 40 picture pixels
  for (int pass = 0; pass < 2; ++pass) {
    if (pass) f.zmin = std::min(f.zmin, -40 / sc);
    const double depth = f.zmax - f.zmin, across = 2 * f.lat;
    u = axis == EyeAxis::Top ? across : depth, v = axis == EyeAxis::Top ? depth : across;
    sc = std::min(kEyeArea / u, kEyeArea / v);
  }
  f.w = int(std::ceil(sc * u)), f.h = int(std::ceil(sc * v));
  f.map = axis == EyeAxis::Top ? Mapping{kPad + sc * f.lat, kTitleH + sc * f.zmax, sc, -sc}
                               : Mapping{kPad - sc * f.zmin, kTitleH + sc * f.lat, sc, -sc};
  f.step = nice_step(48 / sc);
  return f;
}

// The grid (numbered every step), the frustum's edges, the view plane, the far plane, the eye.
void draw_eye_scaffold(Canvas& cv, const EyeFrame& f, const Camera& cam) {
  const double s = f.step, bottom = kTitleH + f.h - 14;
  // Numbers at the left end of each line across the page and the bottom end of each line up
  // it; none at the bottom-left corner, where both would meet.
  auto number = [&](dvec2 p, bool across, const std::string& text) {
    if (!across || p.y < bottom) cv.text(p.x + 3, p.y - 3, text, kGridText, 11);
  };
  for (double k = std::ceil(f.zmin / s); k * s <= f.zmax; ++k) {
    const double z = k * s + 0.0;  // + 0.0: no "-0"
    cv.line(f.at(z, -f.lat), f.at(z, f.lat), z == 0 ? kAxis : kGrid);
    number(f.at(z, -f.lat), f.axis == EyeAxis::Top, fmt("z=%g", z));
  }
  for (double k = std::ceil(-f.lat / s); k * s <= f.lat; ++k) {
    const double l = k * s + 0.0;
    cv.line(f.at(f.zmin, l), f.at(f.zmax, l), l == 0 ? kAxis : kGrid);
    number(f.at(f.zmin, l), f.axis == EyeAxis::Side,
           fmt(f.axis == EyeAxis::Top ? "x=%g" : "y=%g", l));
  }
  const double zend = f.far_shown ? cam.F : f.zmax;
  for (double side : {-1.0, 1.0})
    cv.line(f.at(0, 0), f.at(zend, side * f.slope * zend), kFrustum, 2);
  cv.line(f.at(cam.D, -f.slope * cam.D), f.at(cam.D, f.slope * cam.D), kViewPlane, 3);
  if (f.far_shown)
    cv.line(f.at(cam.F, -f.slope * cam.F), f.at(cam.F, f.slope * cam.F), kFarPlane, 3);
  cv.mark(f.at(0, 0), 4, okabe_ito::black, true);
  // behind it
  cv.label(f.at(0, 0) + (f.axis == EyeAxis::Top ? dvec2(0, 18) : dvec2(-24, 14)), "eye",
           okabe_ito::black);
}

std::vector<Key> eye_keys(const Context& c, const EyeFrame& f) {
  const Camera& cam = c.scene.camera;
  const double a = double(c.scene.width) / c.scene.height;
  std::vector<Key> keys;
  keys.push_back({Key::Line, kFrustum,
                  f.axis == EyeAxis::Top
                      ? "frustum edges x = +/-(h a / D) z = +/-" + fmt("%.4g", f.slope) +
                            " z  (h = " + fmt("%g", cam.h) + ", a = W/H = " + fmt("%.4g", a) +
                            ", D = " + fmt("%g", cam.D) + "; E10)"
                      : "frustum edges y = +/-(h / D) z = +/-" + fmt("%.4g", f.slope) +
                            " z  (h = " + fmt("%g", cam.h) + ", D = " + fmt("%g", cam.D) +
                            "; E10)"});
  keys.push_back({Key::Line, kViewPlane, "view plane z = D = " + fmt("%g", cam.D)});
  keys.push_back(f.far_shown
                     ? Key{Key::Line, kFarPlane, "far plane z = F = " + fmt("%g", cam.F)}
                     : Key{Key::Note, kWhite,
                           "far plane z = F = " + fmt("%g", cam.F) +
                               ": off the picture (over 1.5 times farther than anything drawn)"});
  keys.push_back({Key::Dot, okabe_ito::black,
                  "the eye at the origin, looking down +z (left-handed: x right, y up)"});
  keys.push_back({Key::Note, kWhite,
                  "scale: grid lines every " + fmt("%g", f.step) +
                      " eye-space units, the same across and up"});
  return keys;
}

void outline_eye(Canvas& cv, const EyeFrame& f, const std::vector<dvec3>& p, Rgb colour,
                 int width) {
  for (size_t i = 0; i < p.size(); ++i)
    cv.line(f.at(p[i]), f.at(p[(i + 1) % p.size()]), colour, width);
}

const char* axis_name(EyeAxis a) { return a == EyeAxis::Top ? "top.png" : "side.png"; }

std::string eye_title(EyeAxis a, const char* what) {
  return std::string(what) + (a == EyeAxis::Top
                                  ? ": eye space from above (x across, z up the page)"
                                  : ": eye space from the side, seen from +x (z across, y up)");
}

// 02-eye/top.png, side.png: every polygon's outline in eye space (E6), projected onto the x-z or
// y-z plane, with the frustum to scale.
ojson eye_picture(const Context& c, const std::string& folder, EyeAxis axis) {
  const EyeFrame f = eye_frame(c.scene, c.s, c.filter, axis);
  std::vector<Key> keys = eye_keys(c, f);
  object_keys(c, keys, Key::Line, ": its polygons' outlines");
  Canvas cv = sheet(eye_title(axis, "eye"), f.w, f.h, keys);
  draw_eye_scaffold(cv, f, c.scene.camera);
  const std::vector<uint32_t> ids = c.polygons();
  for (uint32_t id : ids)
    outline_eye(cv, f, c.eye_corners(id), object_colour(c.s.world.topology.object[id]),
                outline_width(ids.size()));
  return save(
      cv, c, folder, axis_name(axis),
      std::string("eye space seen from ") +
          (axis == EyeAxis::Top ? "above (x-z)" : "the side (y-z)") +
          ": the eye, the view plane z = D, the far plane z = F, the frustum's edges and every polygon's outline, to scale");
}

// 04-clip/top.png, side.png: the same views after clipping (E11-E13): what was clipped off is
// faded, and every vertex the clipper made is marked.
ojson clip_eye_picture(const Context& c, const std::string& folder, EyeAxis axis) {
  const EyeFrame f = eye_frame(c.scene, c.s, c.filter, axis);
  std::vector<Key> keys = eye_keys(c, f);
  keys.push_back({Key::Line, tint(object_colour(0), 35),
                  "faded: a polygon before clipping (the parts clipped off stay faded)"});
  keys.push_back({Key::Line, object_colour(0),
                  "solid: the polygon after clipping (E11-E13), in the colour of its object"});
  keys.push_back({Key::Square, okabe_ito::black,
                  "a vertex the clipper made, where an edge crosses a plane (E13)"});
  keys.push_back(
      {Key::Note, kWhite, "culled polygons (E9) are left out: they never reach the clipper"});
  object_keys(c, keys, Key::Line, "");
  Canvas cv = sheet(eye_title(axis, "clip"), f.w, f.h, keys);
  draw_eye_scaffold(cv, f, c.scene.camera);
  const std::vector<uint32_t> ids = c.polygons();
  const int width = outline_width(ids.size());
  for (uint32_t id : c.s.cull.visible)
    if (c.drawn(id))
      outline_eye(cv, f, c.eye_corners(id), tint(object_colour(c.s.world.topology.object[id]), 35),
                  width);
  const ClipOut& clip = c.s.clip;
  const std::vector<int64_t> src = corner_sources(c);
  for (size_t k = 0; k < clip.size(); ++k) {
    if (!c.drawn(clip.ids[k])) continue;
    std::vector<dvec3> p;
    for (uint32_t i : clip.corners(k)) p.push_back(clip_to_eye(c, clip.vertices[i].p, src[i]));
    outline_eye(cv, f, p, object_colour(c.s.world.topology.object[clip.ids[k]]), width);
    size_t corner = 0;
    for (uint32_t i : clip.corners(k))
      if (const dvec3& q = p[corner++]; src[i] < 0) cv.mark(f.at(q), 4, okabe_ito::black, false);
  }
  return save(cv, c, folder, axis_name(axis),
              std::string("eye space after clipping, seen from ") +
                  (axis == EyeAxis::Top ? "above (x-z)" : "the side (y-z)") +
                  ": the parts clipped off faded, every vertex the clipper made marked");
}

}  // namespace pictures

using namespace pictures;

Mapping eye_mapping(const Scene& scene, const StageOutputs& stages, const TraceFilter& filter,
                    EyeAxis axis) {
  return eye_frame(scene, stages, filter, axis).map;
}

}  // namespace pt
