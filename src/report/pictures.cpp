// The trace's pictures: one function per picture, on a small Canvas over OpenImageIO's
// ImageBufAlgo (render_line, render_box, render_text). See pictures.h for the mappings.
#include "report/pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include "base/parallel.h"
#include "pipeline/reflection.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace IBA = OIIO::ImageBufAlgo;

Rgb object_colour(uint32_t object) {
  using namespace okabe_ito;
  const Rgb cycle[] = {orange, blue, vermillion, sky, purple, green};
  return cycle[object % 6];
}

Rgb polygon_colour(uint32_t k) {
  using namespace okabe_ito;
  const Rgb cycle[] = {blue, orange, green, vermillion, sky, purple};
  return cycle[k % 6];
}

Rgb tint(Rgb c, int percent) {
  auto t = [&](int v) { return uint8_t(255 - ((255 - v) * percent + 50) / 100); };
  return {t(c.r), t(c.g), t(c.b)};
}

namespace {

// ---------------------------------------------------------------------------------- layout

constexpr int kPad = 16;      // around the drawing
constexpr int kTitleH = 40;   // the title line above the drawing; the drawing starts at (kPad, kTitleH)
constexpr int kLineH = 18;    // one legend line
constexpr int kFont = 13;     // labels and legend
constexpr int kMinWidth = 820;
constexpr int kMaxLabels = 100;       // polygon ids are written when at most this many are drawn
constexpr int kMaxVertexLabels = 60;  // the screen picture's vertex labels likewise
constexpr Rgb kGrid{222, 222, 222}, kGridText{110, 110, 110}, kAxis{160, 160, 160}, kDark{70, 70, 70};
const Rgb kNone = tint(okabe_ito::yellow, 45);  // shade: no E24 here

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// 1, 2 or 5 times a power of ten, at least x: a grid step a reader can add up.
double nice_step(double x) {
  if (!(x > 0) || !std::isfinite(x)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double k : {1.0, 2.0, 5.0, 10.0})
    if (k * p >= x) return k * p;
  return 10 * p;
}

// The font: the file itself when it is where Debian puts it (a name is looked up on every call).
const std::string& font() {
  static const std::string f = [] {
    for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf", "/usr/share/fonts/TTF/DejaVuSansMono.ttf",
                          "/usr/local/share/fonts/DejaVuSansMono.ttf"})
      if (std::filesystem::exists(p)) return std::string(p);
    return std::string("DejaVuSansMono");
  }();
  return f;
}

// Liang-Barsky: the part of segment ab inside [x0, x1] x [y0, y1]; false if none.
bool clip_segment(dvec2& a, dvec2& b, double x0, double y0, double x1, double y1) {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) return false;
  const dvec2 d = b - a;
  double t0 = 0, t1 = 1;
  auto side = [&](double p, double q) {  // inside where p t <= q
    if (p == 0) return q >= 0;
    const double r = q / p;
    if (p < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
    return t0 <= t1;
  };
  if (!side(-d.x, a.x - x0) || !side(d.x, x1 - a.x) || !side(-d.y, a.y - y0) || !side(d.y, y1 - a.y)) return false;
  b = a + t1 * d, a = a + t0 * d;
  return true;
}

// ---------------------------------------------------------------------------------- canvas

// An RGB picture, white, drawn on only through ImageBufAlgo. Everything but text is kept inside
// the clip rectangle (the drawing area, once the sheet has drawn its title and legend).
class Canvas {
 public:
  Canvas(int w, int h) : buf_(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8)), roi_(buf_.roi()) { IBA::fill(buf_, f(kWhite), OIIO::ROI(), 1); }

  void clip(int x, int y, int w, int h) { roi_ = OIIO::ROI(x, x + w, y, y + h, 0, 1, 0, 3); }

  // Does the box of pixels i0..i1, j0..j1 meet the clip rectangle? OIIO's render_box asserts
  // (and aborts) on a box wholly outside its ROI: a label beside the title area is such a box.
  bool meets_clip(int i0, int j0, int i1, int j1) const {
    return i1 >= roi_.xbegin && i0 < roi_.xend && j1 >= roi_.ybegin && j0 < roi_.yend;
  }

  void line(dvec2 a, dvec2 b, Rgb c, int width = 1, bool dashed = false) {
    if (!clip_segment(a, b, roi_.xbegin, roi_.ybegin, roi_.xend - 1e-6, roi_.yend - 1e-6)) return;
    const double len = glm::length(b - a);
    if (!dashed || len == 0) return solid(a, b, c, width);
    const dvec2 d = (b - a) / len;
    for (double s = 0; s < len; s += 12) solid(a + d * s, a + d * std::min(len, s + 7), c, width);  // 7 on, 5 off
  }

  // Picture pixels floor(x0) .. floor(x1) - 1 across, likewise down: the square [x0, x1) x [y0, y1).
  void box(double x0, double y0, double x1, double y1, Rgb c, bool fill = true) {
    const int i0 = int(std::floor(x0)), j0 = int(std::floor(y0)), i1 = int(std::floor(x1)) - 1, j1 = int(std::floor(y1)) - 1;
    if (i1 >= i0 && j1 >= j0 && meets_clip(i0, j0, i1, j1)) IBA::render_box(buf_, i0, j0, i1, j1, f(c), fill, roi_, 1);
  }

  // A square mark of side 2 half + 1 centred on the picture pixel holding p.
  void mark(dvec2 p, int half, Rgb c, bool fill) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6) return;
    const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
    if (meets_clip(x - half, y - half, x + half, y + half)) IBA::render_box(buf_, x - half, y - half, x + half, y + half, f(c), fill, roi_, 1);
  }

  void text(double x, double y, const std::string& s, Rgb c, int size = kFont, IBA::TextAlignX ax = IBA::TextAlignX::Left,
            IBA::TextAlignY ay = IBA::TextAlignY::Baseline) {
    // OIIO's render_text asserts on text anchored off the picture (a vertex projected from
    // just in front of the eye lands far outside): such a label is not drawn.
    const OIIO::ImageSpec& spec = buf_.spec();
    if (!(x >= 0 && y >= 0 && x < spec.width && y < spec.height)) return;
    if (!IBA::render_text(buf_, int(std::floor(x)), int(std::floor(y)), s, size, font(), f(c), ax, ay, 0, roi_, 1))
      throw std::runtime_error("pictures: cannot draw text with the font DejaVuSansMono (" + buf_.geterror() +
                               "); install the Debian package fonts-dejavu-core (tools/deps does), or trace with --no-pictures");
  }

  // Text centred on p, on a white box that keeps it readable over lines.
  void label(dvec2 p, const std::string& s, Rgb c, int size = kFont) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6) return;
    const dvec2 e = label_size(s, size);
    box(p.x - e.x / 2, p.y - e.y / 2, p.x + e.x / 2, p.y + e.y / 2, kWhite);
    text(p.x, p.y, s, c, size, IBA::TextAlignX::Center, IBA::TextAlignY::Center);
  }
  // A label's box: DejaVu Sans Mono is 0.6 em a character.
  static dvec2 label_size(const std::string& s, int size = kFont) { return {0.61 * size * double(s.size()) + 4, size + 2.0}; }

  // An image of w x h linear RGB floats, each pixel an m x m square, top-left corner at (x, y).
  void image(int x, int y, int w, int h, const std::vector<float>& rgb, int m) {
    OIIO::ImageBuf src(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT), const_cast<float*>(rgb.data()));
    const OIIO::ImageBuf big = IBA::resample(src, false, OIIO::ROI(0, w * m, 0, h * m, 0, 1, 0, 3), 1);  // nearest: exact
    IBA::paste(buf_, x, y, 0, 0, big, OIIO::ROI(), 1);
  }

  // 8-bit RGB as drawn; a fresh spec carries no time stamp, so the bytes depend on the pixels only.
  void save(const std::string& path) const {
    OIIO::ImageSpec spec = buf_.spec();
    spec.attribute("png:filter", 8);  // no row filter: twice as fast to write, and flat pictures still compress well
    auto out = OIIO::ImageOutput::create(path);
    if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, buf_.localpixels()) || !out->close())
      throw std::runtime_error(path + ": cannot write the picture: " + (out ? out->geterror() : OIIO::geterror()));
  }

 private:
  static std::array<float, 3> f(Rgb c) { return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f}; }

  void solid(dvec2 a, dvec2 b, Rgb c, int width) {
    const bool steep = std::abs(b.y - a.y) > std::abs(b.x - a.x);
    for (int k = -(width - 1) / 2; k <= width / 2; ++k) {  // thicker lines: copies side by side
      const int dx = steep ? k : 0, dy = steep ? 0 : k;
      IBA::render_line(buf_, int(std::floor(a.x)) + dx, int(std::floor(a.y)) + dy, int(std::floor(b.x)) + dx,
                       int(std::floor(b.y)) + dy, f(c), false, roi_, 1);
    }
  }

  OIIO::ImageBuf buf_;
  OIIO::ROI roi_;
};

// Labels that do not cover one another: each goes to the first free spot of a few around its
// point (above, below, right, left, ...), or above it when none is free.
class Labels {
 public:
  // With `centred`, the point itself is tried first (a polygon's id at its centre).
  void add(Canvas& cv, dvec2 p, const std::string& s, Rgb c, bool centred = false) {
    const dvec2 e = Canvas::label_size(s);
    const double dx = e.x / 2 + 6, dy = e.y / 2 + 5;
    const dvec2 spots[] = {{0, 0}, {0, -dy}, {0, dy}, {dx, 0}, {-dx, 0}, {dx, -dy}, {-dx, -dy}, {dx, dy}, {-dx, dy}, {0, -3 * dy}, {0, 3 * dy}};
    const size_t first = centred ? 0 : 1;
    dvec2 at = p + spots[first];
    for (size_t k = first; k < std::size(spots); ++k)
      if (free(p + spots[k], e)) {
        at = p + spots[k];
        break;
      }
    placed_.push_back({at, e});
    cv.label(at, s, c);
  }

 private:
  bool free(dvec2 at, dvec2 e) const {
    for (const auto& [q, f] : placed_)
      if (std::abs(q.x - at.x) < (e.x + f.x) / 2 && std::abs(q.y - at.y) < (e.y + f.y) / 2) return false;
    return true;
  }
  std::vector<std::pair<dvec2, dvec2>> placed_;
};

// One legend line: a swatch, then what it means.
struct Key {
  enum Kind { Line, Dashed, Cell, Square, Dot, Slash, Backslash, Cross, Note, Ramp } kind;
  Rgb colour;
  std::string text;
};

void draw_key(Canvas& c, int y, const Key& k) {
  const double x = kPad, mid = y + kLineH / 2.0;
  switch (k.kind) {
    case Key::Line: c.line({x, mid}, {x + 28, mid}, k.colour, 2); break;
    case Key::Dashed: c.line({x, mid}, {x + 28, mid}, k.colour, 2, true); break;
    case Key::Cell: c.box(x + 6, mid - 6, x + 22, mid + 7, k.colour), c.box(x + 6, mid - 6, x + 22, mid + 7, kAxis, false); break;
    case Key::Square: c.mark({x + 14, mid}, 4, k.colour, false); break;
    case Key::Dot: c.mark({x + 14, mid}, 2, k.colour, true); break;
    case Key::Slash: c.line({x + 8, mid + 6}, {x + 20, mid - 6}, k.colour, 2); break;
    case Key::Backslash: c.line({x + 8, mid - 6}, {x + 20, mid + 6}, k.colour, 2); break;
    case Key::Cross: c.line({x + 8, mid + 6}, {x + 20, mid - 6}, k.colour, 2), c.line({x + 8, mid - 6}, {x + 20, mid + 6}, k.colour, 2); break;
    case Key::Note: break;
    case Key::Ramp:
      for (int i = 0; i <= 10; ++i) {
        const uint8_t v = uint8_t(std::lround(i * 25.5));
        c.box(x + i * 3, mid - 6, x + i * 3 + 3, mid + 7, Rgb{v, v, v});
      }
      break;
  }
  c.text(x + 40, mid + kFont / 2.0 - 1, k.text, okabe_ito::black);
}

// A picture's sheet: the title, a drawing area of dw x dh at (kPad, kTitleH) with a thin frame,
// and the legend under it. Drawing is then clipped to the area.
Canvas sheet(const std::string& title, int dw, int dh, const std::vector<Key>& keys) {
  const int w = std::max(dw + 2 * kPad, kMinWidth), h = kTitleH + dh + kPad + int(keys.size()) * kLineH + kPad;
  Canvas c(w, h);
  c.text(kPad, 26, title, okabe_ito::black, 15);
  c.box(kPad - 1, kTitleH - 1, kPad + dw + 1, kTitleH + dh + 1, kAxis, false);
  int y = kTitleH + dh + kPad / 2;
  for (const Key& k : keys) draw_key(c, y, k), y += kLineH;
  c.clip(kPad, kTitleH, dw, dh);
  return c;
}

// ---------------------------------------------------------------------------------- context

struct Context {
  const Scene& scene;
  const Plan& plan;
  const StageOutputs& s;
  const Frame& frame;
  const TraceFilter& filter;
  std::string dir;
  dmat4 P;  // E10, as clip_stage builds it

  bool drawn(uint32_t id) const { return !filter.polygons || filter.polygons->count(id); }
  std::vector<uint32_t> polygons() const {
    std::vector<uint32_t> ids;
    for (uint32_t id = 0; id < s.world.topology.polygons(); ++id)
      if (drawn(id)) ids.push_back(id);
    return ids;
  }
  // Polygon id's corners in eye space.
  std::vector<dvec3> eye_corners(uint32_t id) const {
    const Topology& t = s.world.topology;
    std::vector<dvec3> p;
    for (uint32_t v : t.corners(id)) p.push_back(s.eye.positions[v]);
    return p;
  }
};

ojson save(const Canvas& canvas, const Context& c, const std::string& folder, const std::string& name, const std::string& shows) {
  canvas.save(c.dir + "/" + folder + "/" + name);
  return {{"file", folder + "/" + name}, {"shows", shows}};
}

// E10, E14, E15: an eye-space point's pixel position (w > 0).
dvec2 to_pixel(const Context& c, const dvec3& e) {
  const dvec4 p = c.P * dvec4(e, 1.0);
  const double inv_w = 1.0 / p.w;
  return {(p.x * inv_w + 1) / 2 * c.scene.width, (1 - p.y * inv_w) / 2 * c.scene.height};
}

// An eye-space edge on the screen, cut where it passes behind the eye: only its part with
// w = (h / D) z > 0 projects (z >= D / 1000 here; the canvas clips what lands far outside).
bool project_edge(const Context& c, dvec3 a, dvec3 b, dvec2& pa, dvec2& pb) {
  const double zc = c.scene.camera.D * 1e-3;
  if (!(a.z >= zc) && !(b.z >= zc)) return false;
  if (!(a.z >= zc)) a += (b - a) * ((zc - a.z) / (b.z - a.z));
  else if (!(b.z >= zc)) b += (a - b) * ((zc - b.z) / (a.z - b.z));
  pa = to_pixel(c, a), pb = to_pixel(c, b);
  return true;
}

// For every corner the clipper wrote: the scene vertex it is (its clip coordinates are P times
// that vertex's eye position, bit for bit, as clip_stage computed them), or -1: a new vertex (E13).
std::vector<int64_t> corner_sources(const Context& c) {
  const ClipOut& clip = c.s.clip;
  const Topology& t = c.s.world.topology;
  std::vector<int64_t> src(clip.vertices.size(), -1);
  for (size_t k = 0; k < clip.size(); ++k)
    for (uint32_t i : clip.corners(k))
      for (uint32_t v : t.corners(clip.ids[k]))
        if (src[i] < 0 && c.P * dvec4(c.s.eye.positions[v], 1.0) == clip.vertices[i].p) src[i] = v;
  return src;
}

// A clipped corner back in eye space: the scene vertex's own position, or P^-1 times a new one.
dvec3 clip_to_eye(const Context& c, const dvec4& p, int64_t source) {
  if (source >= 0) return c.s.eye.positions[size_t(source)];
  const dvec4 e = glm::inverse(c.P) * p;
  return dvec3(e) / e.w;
}

// Objects drawn, with their colour, for a legend (at most 8 lines).
void object_keys(const Context& c, std::vector<Key>& keys, Key::Kind kind, const std::string& suffix) {
  std::vector<bool> seen(c.scene.objects.size());
  for (uint32_t id : c.polygons()) seen[c.s.world.topology.object[id]] = true;
  int shown = 0, more = 0;
  for (uint32_t o = 0; o < seen.size(); ++o) {
    if (!seen[o]) continue;
    if (shown++ < 8) keys.push_back({kind, object_colour(o), "object " + std::to_string(o) + ": " + c.scene.objects[o].name + suffix});
    else ++more;
  }
  if (more) keys.push_back({Key::Note, kWhite, "and " + std::to_string(more) + " more objects (the colours repeat)"});
}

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
  dvec2 at(double z, double lateral) const { return axis == EyeAxis::Top ? map(lateral, z) : map(z, lateral); }
  dvec2 at(const dvec3& e) const { return at(e.z, axis == EyeAxis::Top ? e.x : e.y); }
};

EyeFrame eye_frame(const Scene& scene, const StageOutputs& s, const TraceFilter& filter, EyeAxis axis) {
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
  for (int pass = 0; pass < 2; ++pass) {  // and room behind the eye for its label: 40 picture pixels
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
    number(f.at(f.zmin, l), f.axis == EyeAxis::Side, fmt(f.axis == EyeAxis::Top ? "x=%g" : "y=%g", l));
  }
  const double zend = f.far_shown ? cam.F : f.zmax;
  for (double side : {-1.0, 1.0}) cv.line(f.at(0, 0), f.at(zend, side * f.slope * zend), kFrustum, 2);
  cv.line(f.at(cam.D, -f.slope * cam.D), f.at(cam.D, f.slope * cam.D), kViewPlane, 3);
  if (f.far_shown) cv.line(f.at(cam.F, -f.slope * cam.F), f.at(cam.F, f.slope * cam.F), kFarPlane, 3);
  cv.mark(f.at(0, 0), 4, okabe_ito::black, true);
  cv.label(f.at(0, 0) + (f.axis == EyeAxis::Top ? dvec2(0, 18) : dvec2(-24, 14)), "eye", okabe_ito::black);  // behind it
}

std::vector<Key> eye_keys(const Context& c, const EyeFrame& f) {
  const Camera& cam = c.scene.camera;
  const double a = double(c.scene.width) / c.scene.height;
  std::vector<Key> keys;
  keys.push_back({Key::Line, kFrustum, f.axis == EyeAxis::Top
      ? "frustum edges x = +/-(h a / D) z = +/-" + fmt("%.4g", f.slope) + " z  (h = " + fmt("%g", cam.h) + ", a = W/H = " + fmt("%.4g", a) + ", D = " + fmt("%g", cam.D) + "; E10)"
      : "frustum edges y = +/-(h / D) z = +/-" + fmt("%.4g", f.slope) + " z  (h = " + fmt("%g", cam.h) + ", D = " + fmt("%g", cam.D) + "; E10)"});
  keys.push_back({Key::Line, kViewPlane, "view plane z = D = " + fmt("%g", cam.D)});
  keys.push_back(f.far_shown ? Key{Key::Line, kFarPlane, "far plane z = F = " + fmt("%g", cam.F)}
                             : Key{Key::Note, kWhite, "far plane z = F = " + fmt("%g", cam.F) + ": off the picture (over 1.5 times farther than anything drawn)"});
  keys.push_back({Key::Dot, okabe_ito::black, "the eye at the origin, looking down +z (left-handed: x right, y up)"});
  keys.push_back({Key::Note, kWhite, "scale: grid lines every " + fmt("%g", f.step) + " eye-space units, the same across and up"});
  return keys;
}

// The polygon ids an eye picture draws, and its line width: thin lines for a dense mesh.
int outline_width(size_t polygons) { return polygons <= kMaxLabels ? 2 : 1; }

void outline_eye(Canvas& cv, const EyeFrame& f, const std::vector<dvec3>& p, Rgb colour, int width) {
  for (size_t i = 0; i < p.size(); ++i) cv.line(f.at(p[i]), f.at(p[(i + 1) % p.size()]), colour, width);
}

const char* axis_name(EyeAxis a) { return a == EyeAxis::Top ? "top.png" : "side.png"; }

std::string eye_title(EyeAxis a, const char* what) {
  return std::string(what) + (a == EyeAxis::Top ? ": eye space from above (x across, z up the page)"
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
  for (uint32_t id : ids) outline_eye(cv, f, c.eye_corners(id), object_colour(c.s.world.topology.object[id]), outline_width(ids.size()));
  return save(cv, c, folder, axis_name(axis),
              std::string("eye space seen from ") + (axis == EyeAxis::Top ? "above (x-z)" : "the side (y-z)") +
                  ": the eye, the view plane z = D, the far plane z = F, the frustum's edges and every polygon's outline, to scale");
}

// 04-clip/top.png, side.png: the same views after clipping (E11-E13): what was clipped off is
// faded, and every vertex the clipper made is marked.
ojson clip_eye_picture(const Context& c, const std::string& folder, EyeAxis axis) {
  const EyeFrame f = eye_frame(c.scene, c.s, c.filter, axis);
  std::vector<Key> keys = eye_keys(c, f);
  keys.push_back({Key::Line, tint(object_colour(0), 35), "faded: a polygon before clipping (the parts clipped off stay faded)"});
  keys.push_back({Key::Line, object_colour(0), "solid: the polygon after clipping (E11-E13), in the colour of its object"});
  keys.push_back({Key::Square, okabe_ito::black, "a vertex the clipper made, where an edge crosses a plane (E13)"});
  keys.push_back({Key::Note, kWhite, "culled polygons (E9) are left out: they never reach the clipper"});
  object_keys(c, keys, Key::Line, "");
  Canvas cv = sheet(eye_title(axis, "clip"), f.w, f.h, keys);
  draw_eye_scaffold(cv, f, c.scene.camera);
  const std::vector<uint32_t> ids = c.polygons();
  const int width = outline_width(ids.size());
  for (uint32_t id : c.s.cull.visible)
    if (c.drawn(id)) outline_eye(cv, f, c.eye_corners(id), tint(object_colour(c.s.world.topology.object[id]), 35), width);
  const ClipOut& clip = c.s.clip;
  const std::vector<int64_t> src = corner_sources(c);
  for (size_t k = 0; k < clip.size(); ++k) {
    if (!c.drawn(clip.ids[k])) continue;
    std::vector<dvec3> p;
    for (uint32_t i : clip.corners(k)) p.push_back(clip_to_eye(c, clip.vertices[i].p, src[i]));
    outline_eye(cv, f, p, object_colour(c.s.world.topology.object[clip.ids[k]]), width);
    for (uint32_t i : clip.corners(k))
      if (src[i] < 0) cv.mark(f.at(p[i - clip.offsets[k]]), 4, okabe_ito::black, false);
  }
  return save(cv, c, folder, axis_name(axis),
              std::string("eye space after clipping, seen from ") + (axis == EyeAxis::Top ? "above (x-z)" : "the side (y-z)") +
                  ": the parts clipped off faded, every vertex the clipper made marked");
}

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
  return {screen_mapping(scene), int(std::ceil(m * 1.5 * scene.width)), int(std::ceil(m * 1.5 * scene.height)),
          std::max(1.0, nice_step(40 / m))};
}

// The margin grey, the viewport white with a line per pixel when there is room, numbered lines
// every step pixels, and the viewport's border.
void draw_screen_scaffold(Canvas& cv, const ScreenFrame& f, const Scene& scene) {
  const double W = scene.width, H = scene.height, m = f.map.sx;
  cv.box(f.map.ox - m * W / 4, f.map.oy - m * H / 4, f.map.ox + m * W * 1.25 + 1, f.map.oy + m * H * 1.25 + 1, Rgb{242, 242, 242});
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
    if (f.map(0, y).y > kTitleH + 24) cv.text(f.map(-W / 4, y).x + 2, f.map(0, y).y - 2, fmt("%g", y), kGridText, 11);
  }
  cv.box(f.map.ox - 1, f.map.oy - 1, f.map.ox + m * W + 2, f.map.oy + m * H + 2, kDark, false);
}

void screen_scale_keys(const Scene& scene, const ScreenFrame& f, std::vector<Key>& keys) {
  keys.push_back({Key::Note, kWhite, "scale: numbers are pixel x (across) and y (down, row 0 at the top), lines every " + fmt("%g", f.step) +
                                         " pixels; 1 image pixel = " + fmt("%.3g", f.map.sx) + " picture pixels"});
  keys.push_back({Key::Note, kWhite, "the dark frame is the " + std::to_string(scene.width) + " x " + std::to_string(scene.height) +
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

void outline_projected(Canvas& cv, const Context& c, const Mapping& map, const std::vector<dvec3>& p, Rgb colour, int width, bool dashed) {
  for (size_t i = 0; i < p.size(); ++i) {
    dvec2 a, b;
    if (project_edge(c, p[i], p[(i + 1) % p.size()], a, b)) cv.line(map(a.x, a.y), map(b.x, b.y), colour, width, dashed);
  }
}

// Screen polygon k's outline, as the screen stage left it.
void outline_screen(Canvas& cv, const ScreenOut& scr, size_t k, const Mapping& map, Rgb colour, int width) {
  const uint32_t a = scr.offsets[k], n = scr.offsets[k + 1] - a;
  for (uint32_t i = 0; i < n; ++i) {
    const ScreenVertex &p = scr.vertices[a + i], &q = scr.vertices[a + (i + 1) % n];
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
ojson cull_picture(const Context& c, const std::string& folder) {
  const ScreenFrame f = screen_frame(c.scene);
  const std::vector<uint32_t> ids = c.polygons();
  std::vector<bool> kept(c.s.world.topology.polygons());
  for (uint32_t id : c.s.cull.visible) kept[id] = true;
  std::vector<Key> keys = {
      {Key::Line, kFront, "kept: a front face (E9: Np . V > 0), or culling is off for its object; id written as 7"},
      {Key::Dashed, kCulled, "culled: a back face (Np . V <= 0), projected here although never drawn; id written as (7)"},
      {Key::Note, kWhite, "each eye-space corner projected by E10, E14, E15; an edge is drawn where it is in front of the eye (w > 0)"}};
  screen_scale_keys(c.scene, f, keys);
  if (ids.size() > size_t(kMaxLabels)) keys.push_back({Key::Note, kWhite, "ids left out: " + std::to_string(ids.size()) + " polygons; narrow with --polygons"});
  Canvas cv = sheet("cull: every polygon on the screen, kept (E9) or culled", f.w, f.h, keys);
  draw_screen_scaffold(cv, f, c.scene);
  const int width = outline_width(ids.size());
  for (bool front : {false, true})  // culled first, so kept faces are on top where they meet
    for (uint32_t id : ids)
      if (kept[id] == front) outline_projected(cv, c, f.map, c.eye_corners(id), front ? kFront : kCulled, width, !front);
  Labels labels;
  if (ids.size() <= size_t(kMaxLabels))
    for (uint32_t id : ids) {
      dvec2 m;
      if (screen_centre(c, c.eye_corners(id), m))
        labels.add(cv, f.map(m.x, m.y), kept[id] ? std::to_string(id) : "(" + std::to_string(id) + ")", kept[id] ? kFront : kCulled, true);
    }
  return save(cv, c, folder, "cull.png", "every polygon in screen space: kept (front) faces solid blue, culled faces dashed vermillion, with polygon ids");
}

// 04-clip/clip.png: each polygon on the screen before clipping (faded) and after (solid), the
// clipper's new vertices marked.
ojson clip_picture(const Context& c, const std::string& folder) {
  const ScreenFrame f = screen_frame(c.scene);
  std::vector<Key> keys = {
      {Key::Line, tint(object_colour(0), 35), "faded: before clipping, the eye-space corners projected (E10, E14, E15) where w > 0"},
      {Key::Line, object_colour(0), "solid: after clipping (E11-E13), what the screen stage gets; in the colour of its object"},
      {Key::Square, okabe_ito::black, "a vertex the clipper made (E13)"}};
  screen_scale_keys(c.scene, f, keys);
  object_keys(c, keys, Key::Line, "");
  Canvas cv = sheet("clip: each polygon on the screen before and after clipping", f.w, f.h, keys);
  draw_screen_scaffold(cv, f, c.scene);
  const int width = outline_width(c.polygons().size());
  for (uint32_t id : c.s.cull.visible)
    if (c.drawn(id)) outline_projected(cv, c, f.map, c.eye_corners(id), tint(object_colour(c.s.world.topology.object[id]), 35), width, false);
  const ScreenOut& scr = c.s.screen;
  const std::vector<int64_t> src = corner_sources(c);
  for (size_t k = 0; k < scr.size(); ++k)
    if (c.drawn(scr.ids[k])) outline_screen(cv, scr, k, f.map, object_colour(c.s.world.topology.object[scr.ids[k]]), width);
  for (size_t k = 0; k < scr.size(); ++k)
    for (uint32_t i : scr.corners(k))
      if (c.drawn(scr.ids[k]) && src[i] < 0) cv.mark(f.map(scr.vertices[i].x, scr.vertices[i].y), 4, okabe_ito::black, false);
  return save(cv, c, folder, "clip.png", "screen-space outlines of each polygon before clipping (faded) and after (solid), new vertices marked");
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
      {Key::Dot, okabe_ito::black, "a vertex at its pixel position x = (xs + 1) W / 2, y = (1 - ys) H / 2 (E14, E15)"},
      {Key::Note, kWhite, write_labels ? "labels: v12 is vertex 12 of 02-eye.json, new a vertex the clipper made; (x, y) in pixels"
                                       : "vertex labels left out: " + std::to_string(labels.size()) + " vertices; narrow with --polygons"},
      {Key::Note, kWhite, "polygon ids at their centres, in the colour of their object"}};
  screen_scale_keys(c.scene, f, keys);
  object_keys(c, keys, Key::Line, "");
  Canvas cv = sheet("screen: the polygons in pixels after the divide (E14) and the viewport (E15)", f.w, f.h, keys);
  draw_screen_scaffold(cv, f, c.scene);
  for (size_t k = 0; k < scr.size(); ++k)
    if (c.drawn(scr.ids[k])) outline_screen(cv, scr, k, f.map, object_colour(c.s.world.topology.object[scr.ids[k]]), outline_width(drawn));
  Labels placed;
  if (drawn <= size_t(kMaxLabels))
    for (size_t k = 0; k < scr.size(); ++k) {
      if (!c.drawn(scr.ids[k])) continue;
      dvec2 m(0.0);
      for (uint32_t i : scr.corners(k)) m += dvec2(scr.vertices[i].x, scr.vertices[i].y);
      m /= double(scr.offsets[k + 1] - scr.offsets[k]);
      placed.add(cv, f.map(m.x, m.y), std::to_string(scr.ids[k]), object_colour(c.s.world.topology.object[scr.ids[k]]), true);
    }
  for (const auto& [p, text] : labels) cv.mark(f.map(p.first, p.second), 2, okabe_ito::black, true);
  if (write_labels)
    for (const auto& [p, text] : labels) placed.add(cv, f.map(p.first, p.second), text, okabe_ito::black);
  return save(cv, c, folder, "screen.png", "the projected polygons in pixel coordinates, every vertex labelled with its id and (x, y)");
}

// ---------------------------------------------------------------------------------- pixel grids

int raster_scale(const Scene& scene) { return std::clamp(1024 / std::max(scene.width, scene.height), 1, 48); }

// Image pixels [x0, x1) x [y0, y1), for a cell picture.
struct Area {
  int x0, y0, x1, y1;
};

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
    cv.text(map(i + 0.5, a.y0).x, map(i, a.y0).y - 4, std::to_string(i), kGridText, 10, IBA::TextAlignX::Center);
  for (int j = (a.y0 + step - 1) / step * step; j < a.y1; j += step)
    cv.text(map(a.x0, j).x - 4, map(a.x0, j + 0.5).y + 4, std::to_string(j), kGridText, 10, IBA::TextAlignX::Right);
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
void draw_spans(Canvas& cv, const Context& c, const Mapping& map, const Area& a, int m, bool numbers) {
  const RasterOut& r = c.s.raster;
  auto drawn = [&](const Span& s) { return c.drawn(c.s.screen.ids[s.polygon]) && s.y >= a.y0 && s.y < a.y1 && s.last >= a.x0 && s.first < a.x1; };
  for (const Span& s : r.spans)
    if (drawn(s)) cv.box(map(s.first, 0).x, map(0, s.y).y, map(s.last + 1, 0).x, map(0, s.y + 1).y, tint(polygon_colour(s.polygon), 45));
  cell_grid(cv, map, a, m);
  std::map<int32_t, int> on_row;  // spans numbered so far on each row: their numbers take turns above and below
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
    cv.text(std::max(xa, map(a.x0, 0).x) + 2, ty, fmt("%.4g", s.xa) + " .. " + fmt("%.4g", s.xb), colour, 11);
  }
  if (m >= 6)
    for (int j = a.y0; j < a.y1; ++j)
      for (int i = a.x0; i < a.x1; ++i) cv.mark(map(i + 0.5, j + 0.5), m >= 12 ? 1 : 0, kDark, true);
}

std::vector<Key> raster_keys(int m) {
  return {{Key::Cell, tint(polygon_colour(0), 45), "a covered pixel, tinted with its polygon's colour (by its place in draw order; later polygons over earlier)"},
          {Key::Line, polygon_colour(0), "a span: from xstart to xend on its scanline's centre y = j + 1/2 (E16), ticks at both ends"},
          {Key::Dot, kDark, "a pixel centre (i + 1/2, j + 1/2): covered iff xstart <= i + 1/2 < xend (E17)"},
          {Key::Note, kWhite, "scale: 1 image pixel = " + std::to_string(m) + " x " + std::to_string(m) + " picture pixels; numbers are pixel columns and rows"}};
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
    cv.label(map((s.first + s.last + 1) / 2.0, s.y + 0.5) + dvec2(0, -map.sy / 2), std::to_string(c.s.screen.ids[k]), polygon_colour(uint32_t(k)));
  }
}

// 06-raster/raster.png: every span of the frame over its magnified pixel grid.
ojson raster_picture(const Context& c, const std::string& folder) {
  const Mapping map = raster_mapping(c.scene);
  const int m = int(map.sx);
  const Area a{0, 0, c.scene.width, c.scene.height};
  std::vector<Key> keys = raster_keys(m);
  if (c.filter.window) keys.push_back({Key::Dashed, okabe_ito::black, "the trace's pixel window (--window), drawn closer in window.png"});
  Canvas cv = cell_sheet("raster: the spans (E16, E17) over the pixel grid", a, m, keys);
  number_cells(cv, map, a, m);
  draw_spans(cv, c, map, a, m, false);
  span_ids(cv, c, map, a);
  if (c.filter.window) {
    const auto& w = *c.filter.window;
    const dvec2 p0 = map(w[0], w[1]), p1 = map(w[2], w[3]);
    const dvec2 corners[4] = {p0, {p1.x, p0.y}, p1, {p0.x, p1.y}};
    for (int k = 0; k < 4; ++k) cv.line(corners[k], corners[(k + 1) % 4], okabe_ito::black, 2, true);
  }
  return save(cv, c, folder, "raster.png", "the spans over the magnified pixel grid: covered pixels filled, each span a bar from xstart to xend, pixel centres as dots");
}

// The trace's window, cut to the image; false when nothing of it is inside.
bool window_area(const Context& c, Area& a) {
  if (!c.filter.window) return false;
  const auto& w = *c.filter.window;
  a = {std::max(0, w[0]), std::max(0, w[1]), std::min(c.scene.width, w[2]), std::min(c.scene.height, w[3])};
  return a.x1 > a.x0 && a.y1 > a.y0;
}

// 06-raster/window.png: the same, closer, for the trace's pixel window, with xstart and xend.
ojson window_picture(const Context& c, const std::string& folder, const Area& a) {
  const Mapping map = window_mapping({a.x0, a.y0, a.x1, a.y1});
  const int m = int(map.sx);
  std::vector<Key> keys = raster_keys(m);
  const bool numbers = m >= 24;
  if (numbers) keys.push_back({Key::Note, kWhite, "beside each bar (above or below it, in turn): its xstart .. xend, in pixels"});
  Canvas cv = cell_sheet("raster: the spans in the pixel window " + std::to_string(a.x0) + "," + std::to_string(a.y0) + " to " +
                             std::to_string(a.x1) + "," + std::to_string(a.y1) + " (--window)",
                         a, m, keys);
  number_cells(cv, map, a, m);
  draw_spans(cv, c, map, a, m, numbers);
  return save(cv, c, folder, "window.png", "the spans in the trace's pixel window, closer, with each span's xstart and xend");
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
  std::vector<uint8_t> lost(size_t(W) * H, 0);  // bit 1: an earlier fragment lost, bit 2: a later one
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
    cells[3 * p] = col.r / 255.0f, cells[3 * p + 1] = col.g / 255.0f, cells[3 * p + 2] = col.b / 255.0f;
  }
  const std::vector<Key> keys = {
      {Key::Cell, tint(polygon_colour(0), 75), "the polygon that owns the pixel: its fragment was nearest (E19: kept iff z < Z); colours by draw order"},
      {Key::Slash, okabe_ito::black, "the owner came later and overwrote an earlier, farther fragment (z < Z)"},
      {Key::Backslash, okabe_ito::black, "a later fragment was farther (z >= Z) and was rejected"},
      {Key::Cross, okabe_ito::black, "both at one pixel"},
      {Key::Note, kWhite, c.plan.depth_test ? "white: no polygon; grey: a polygon --polygons leaves out"
                                            : "the plan left the depth test (E19) out (culling alone decides): the last fragment wins"},
      {Key::Note, kWhite, "scale: 1 image pixel = " + std::to_string(m) + " x " + std::to_string(m) + " picture pixels"}};
  const Area a{0, 0, W, H};
  Canvas cv = cell_sheet("depth: where each polygon won and lost the depth test (E18, E19)", a, m, keys);
  number_cells(cv, map, a, m);
  cv.image(int(map.ox), int(map.oy), W, H, cells, m);
  cell_grid(cv, map, a, m);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const uint8_t l = lost[size_t(j) * W + i];
      if (l & 1) cv.line(map(i + 0.15, j + 0.85), map(i + 0.85, j + 0.15), okabe_ito::black, m >= 12 ? 2 : 1);
      if (l & 2) cv.line(map(i + 0.15, j + 0.15), map(i + 0.85, j + 0.85), okabe_ito::black, m >= 12 ? 2 : 1);
    }
  span_ids(cv, c, map, a);
  return save(cv, c, folder, "depth-test.png", "each pixel coloured by the polygon that won it in the z-buffer; / where the winner overwrote a farther fragment, \\ where a later fragment was rejected");
}

// ---------------------------------------------------------------------------------- shade

Shading model_of(const Context& c, uint32_t id) { return c.scene.shading_of(c.scene.objects[c.s.world.topology.object[id]]); }

// E24's three terms, intensities before the colour C multiplies: I = C (ambient + diffuse) + specular.
struct Terms {
  dvec3 t[3];
};
Terms terms_at(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N) {
  const Reflection r = reflect(scene, m, P, N, scene.camera.eye);
  dvec3 ambient(0.0);
  for (const Light& l : scene.lights)
    if (l.type == Light::Ambient) ambient += l.intensity;
  ambient *= m.ka;
  return {{ambient, r.A - ambient, r.S}};
}

// Gouraud term by term: E24's three terms at every vertex of a Gouraud polygon, and its N and P,
// carried to the pixels by the clip, screen and raster stages themselves (E13, E14, E20), just as
// they carry I. Slots: N 0-2, P 3-5, then ambient, diffuse, specular 6-14.
RasterOut carry_terms(const Context& c) {
  const Topology& t = c.s.world.topology;
  Attributes layout;
  layout.N = layout.add(3), layout.P = layout.add(3), layout.add(9);
  WorldOut w;
  w.topology = t;
  w.attributes.assign(t.vertices * layout.count, 0.0);
  for (uint32_t id = 0; id < t.polygons(); ++id) {
    if (model_of(c, id) != Shading::Gouraud) continue;
    const Material& mat = c.scene.objects[t.object[id]].material;
    for (uint32_t v : t.corners(id)) {
      const dvec3 &N = c.s.world.vertex_normals[v], &P = c.s.world.positions[v];
      const Terms e = terms_at(c.scene, mat, P, N);  // as the world stage evaluates E24 at the vertex
      double* a = &w.attributes[size_t(v) * layout.count];
      for (int q = 0; q < 3; ++q) a[q] = N[q], a[3 + q] = P[q], a[6 + q] = e.t[0][q], a[9 + q] = e.t[1][q], a[12 + q] = e.t[2][q];
    }
  }
  Plan plan = c.plan;
  plan.attributes = layout;
  const ScreenOut screen = screen_stage(c.scene, clip_stage(c.scene, plan, w, c.s.eye, c.s.cull, nullptr), nullptr);
  RasterOut r = raster_stage(c.scene, screen, nullptr);
  if (r.spans.size() != c.s.raster.spans.size()) throw std::logic_error("pictures: carried spans differ from the frame's; this is a bug in pipetrace");
  return r;
}

// The shade picture's panels, W x H RGB each: 0-3 as each polygon is shaded (ambient, diffuse,
// specular, the frame's I), 4-7 for Gouraud polygons E24 evaluated at each pixel instead.
struct ShadePanels {
  std::array<std::vector<float>, 8> rgb;
  bool gouraud = false, lit = false;
};

void put(std::vector<float>& img, size_t p, const dvec3& v) {
  for (int q = 0; q < 3; ++q) img[3 * p + q] = float(std::clamp(v[q], 0.0, 1.0));
}

ShadePanels shade_panels(const Context& c) {
  ShadePanels sp;
  const size_t n = size_t(c.scene.width) * c.scene.height;
  const dvec3 none(kNone.r / 255.0, kNone.g / 255.0, kNone.b / 255.0);
  for (uint32_t id : c.polygons()) sp.gouraud |= model_of(c, id) == Shading::Gouraud, sp.lit |= model_of(c, id) != Shading::None;  // as shade_layout
  for (auto& img : sp.rgb) img.resize(n * 3);
  const RasterOut carried = sp.gouraud ? carry_terms(c) : RasterOut{};
  const RasterOut& r = c.s.raster;
  double v[18];
  for (size_t p = 0; p < n; ++p) {
    for (int k = 0; k < 8; ++k) put(sp.rgb[k], p, none);
    put(sp.rgb[3], p, dvec3(c.frame.rgb[3 * p], c.frame.rgb[3 * p + 1], c.frame.rgb[3 * p + 2]));
    const int32_t si = c.s.depth.owner[p];
    if (si < 0) continue;
    const uint32_t id = c.s.screen.ids[r.spans[size_t(si)].polygon];
    const Shading model = model_of(c, id);
    if (!c.drawn(id) || model == Shading::None) continue;
    const Material& mat = c.scene.objects[c.s.world.topology.object[id]].material;
    const int32_t i = int32_t(p % c.scene.width);
    Terms as_shaded{};
    if (model == Shading::Flat) as_shaded = terms_at(c.scene, mat, c.s.world.centroids[id], c.s.world.face_normals[id]);  // E25
    if (model == Shading::Phong) {  // E22: N and P interpolated, N normalised, E24 here
      interpolate_at(r, uint32_t(si), i, v);
      as_shaded = terms_at(c.scene, mat, dvec3(v[r.layout.P], v[r.layout.P + 1], v[r.layout.P + 2]),
                           unit_or_zero(dvec3(v[r.layout.N], v[r.layout.N + 1], v[r.layout.N + 2])));
    }
    if (model == Shading::Gouraud) {  // E21: each term interpolated, as I is
      interpolate_at(carried, uint32_t(si), i, v);
      for (int k = 0; k < 3; ++k) as_shaded.t[k] = dvec3(v[6 + 3 * k], v[7 + 3 * k], v[8 + 3 * k]);
      const Terms here = terms_at(c.scene, mat, dvec3(v[3], v[4], v[5]), unit_or_zero(dvec3(v[0], v[1], v[2])));
      dvec2 uv(0.0);
      if (mat.texture) interpolate_at(r, uint32_t(si), i, v), uv = dvec2(v[r.layout.uv], v[r.layout.uv + 1]);
      const dvec3 C = surface_colour(mat, uv);
      for (int k = 0; k < 3; ++k) put(sp.rgb[4 + k], p, here.t[k]);
      put(sp.rgb[7], p, C * (here.t[0] + here.t[1]) + here.t[2]);  // E24
    }
    for (int k = 0; k < 3; ++k) put(sp.rgb[k], p, as_shaded.t[k]);
  }
  return sp;
}

// The pixels the drawn polygons own, in a box 2 pixels wider; the whole image when none.
Area owned_box(const Context& c) {
  const int W = c.scene.width, H = c.scene.height;
  Area a{W, H, 0, 0};
  for (size_t p = 0; p < c.s.depth.owner.size(); ++p) {
    const int32_t si = c.s.depth.owner[p];
    if (si < 0 || !c.drawn(c.s.screen.ids[c.s.raster.spans[size_t(si)].polygon])) continue;
    const int i = int(p % W), j = int(p / W);
    a = {std::min(a.x0, i), std::min(a.y0, j), std::max(a.x1, i + 1), std::max(a.y1, j + 1)};
  }
  if (a.x1 <= a.x0) return {0, 0, W, H};
  return {std::max(0, a.x0 - 2), std::max(0, a.y0 - 2), std::min(W, a.x1 + 2), std::min(H, a.y1 + 2)};
}

std::vector<float> crop(const std::vector<float>& rgb, int W, const Area& a) {
  std::vector<float> out;
  for (int j = a.y0; j < a.y1; ++j) out.insert(out.end(), rgb.begin() + (size_t(j) * W + a.x0) * 3, rgb.begin() + (size_t(j) * W + a.x1) * 3);
  return out;
}

const char* shade_panel_name(int k, bool gouraud) {
  const char* names[8] = {"ambient  ka I_amb", "diffuse  sum Ii kd max(0, N.L)", "specular  sum Ii ks max(0, R.V)^n",
                          "I: the frame", "ambient, E24 at each pixel", "diffuse, E24 at each pixel", "specular, E24 at each pixel",
                          "I = C (ambient + diffuse) + specular, E24 at each pixel"};
  return k == 3 && gouraud ? "I: the frame (Gouraud: I interpolated, E21)" : names[k];
}

// Where the shade picture's panels go: each shows the box around what is drawn, m picture
// pixels an image pixel. Gouraud: a column per variant and a row per term; else 2 x 2.
struct ShadeLayout {
  Area a;
  bool gouraud = false;
  int m = 1, cols = 2, rows = 2, pw = 0, ph = 0;  // pw, ph: a panel with its gap and its name
  int panels() const { return gouraud ? 8 : 4; }
  // The top-left corner of panel k's name line; its image starts kLineH lower.
  dvec2 corner(int k) const {
    const int col = gouraud ? k / 4 : k % 2, row = gouraud ? k % 4 : k / 2;
    return {double(kPad + col * pw), double(kTitleH + row * ph)};
  }
};

ShadeLayout shade_layout(const Context& c) {
  ShadeLayout l;
  l.a = owned_box(c);
  for (uint32_t id : c.polygons()) l.gouraud |= model_of(c, id) == Shading::Gouraud;
  l.rows = l.gouraud ? 4 : 2;
  const int W = l.a.x1 - l.a.x0, H = l.a.y1 - l.a.y0;
  l.m = std::clamp(std::min((1500 - (l.cols + 1) * kPad) / (l.cols * W), (1300 - l.rows * kLineH) / (l.rows * H)), 1, 16);
  l.pw = l.m * W + kPad, l.ph = l.m * H + kLineH + 4;
  return l;
}

// 08-shade/terms.png: E24 term by term at every pixel the z-buffer kept, over the box around
// what is drawn.
ojson shade_picture(const Context& c, const std::string& folder) {
  const ShadePanels sp = shade_panels(c);
  const ShadeLayout l = shade_layout(c);
  const Area& a = l.a;
  std::vector<Key> keys = {
      {Key::Ramp, kWhite, "intensity 0 (black) to 1 (white), clamped; each colour channel on its own (white light: grey)"},
      {Key::Cell, kNone, "no E24 here: background, an unlit polygon, or one --polygons leaves out"},
      {Key::Note, kWhite, "as shaded: flat at the centroid (E25), Gouraud each term interpolated as I is (E20, E21), Phong per pixel (E22)"},
      {Key::Note, kWhite, "scale: 1 image pixel = " + std::to_string(l.m) + " x " + std::to_string(l.m) + " picture pixels; shown: pixels " +
                              std::to_string(a.x0) + " to " + std::to_string(a.x1 - 1) + " across, " + std::to_string(a.y0) + " to " +
                              std::to_string(a.y1 - 1) + " down"}};
  if (l.gouraud) keys.insert(keys.begin() + 3, {Key::Note, kWhite, "right: Gouraud polygons with E24 at each pixel instead (N, P interpolated as Phong does, E22)"});
  if (!sp.lit) keys.insert(keys.begin() + 2, {Key::Note, kWhite, "nothing drawn is lit: only I, the colour as it is, has values"});
  Canvas cv = sheet("shade: the reflection model E24 term by term", l.cols * l.pw - kPad, l.rows * l.ph, keys);
  for (int k = 0; k < l.panels(); ++k) {
    const dvec2 p = l.corner(k);
    cv.text(p.x, p.y + kLineH - 4, shade_panel_name(k, l.gouraud), okabe_ito::black);
    cv.image(int(p.x), int(p.y) + kLineH, a.x1 - a.x0, a.y1 - a.y0, crop(sp.rgb[size_t(k)], c.scene.width, a), l.m);
  }
  return save(cv, c, folder, "terms.png", "E24 term by term: ambient, diffuse (N.L), specular and I at every visible pixel; for Gouraud also E24 evaluated per pixel, to compare");
}

}  // namespace

// ---------------------------------------------------------------------------------- mappings

Mapping eye_mapping(const Scene& scene, const StageOutputs& stages, const TraceFilter& filter, EyeAxis axis) {
  return eye_frame(scene, stages, filter, axis).map;
}

Mapping screen_mapping(const Scene& scene) {
  const double m = screen_scale(scene);
  return {kPad + m * scene.width / 4.0, kTitleH + m * scene.height / 4.0, m, m};
}

Mapping raster_mapping(const Scene& scene) {
  const double m = raster_scale(scene);
  return {double(kPad + kGutterX), double(kTitleH + kGutterY), m, m};
}

Mapping window_mapping(const std::array<int, 4>& w) {
  const double m = std::clamp(900 / std::max(w[2] - w[0], w[3] - w[1]), 1, 96);
  return {kPad + kGutterX - m * w[0], kTitleH + kGutterY - m * w[1], m, m};
}

Mapping shade_mapping(const Scene& scene, const Plan& plan, const StageOutputs& stages, const TraceFilter& filter, int panel) {
  static const Frame no_frame;
  const ShadeLayout l = shade_layout(Context{scene, plan, stages, no_frame, filter, "", dmat4(1.0)});
  const dvec2 p = l.corner(panel);
  return {p.x - l.m * l.a.x0, p.y + kLineH - l.m * l.a.y0, double(l.m), double(l.m)};
}

// ---------------------------------------------------------------------------------- all

void draw_pictures(const Scene& scene, const Plan& plan, const RunResult& result, Recorder& rec) {
  const StageLog* any = nullptr;
  for (int s = 0; s < kStageCount && !any; ++s) any = rec.stage(Stage(s));
  if (!any) return;
  const Context c{scene, plan, result.stages, result.frame, any->filter(), rec.dir(),
                  perspective(scene.camera, double(scene.width) / scene.height)};
  // Each stage's pictures are drawn from the stage outputs alone, into files of their own: they
  // are drawn on as many threads as there are, and named in their stage's header in order.
  struct Task {
    Stage stage;
    std::function<ojson(const std::string&)> draw;
    ojson pictures;
  };
  std::vector<Task> tasks;
  auto stage = [&](Stage s, std::function<ojson(const std::string&)> draw) {
    if (rec.stage(s)) tasks.push_back({s, std::move(draw), {}});
  };
  stage(Stage::Eye, [&](const std::string& f) { return ojson::array({eye_picture(c, f, EyeAxis::Top), eye_picture(c, f, EyeAxis::Side)}); });
  stage(Stage::Cull, [&](const std::string& f) { return ojson::array({cull_picture(c, f)}); });
  stage(Stage::Clip, [&](const std::string& f) {
    return ojson::array({clip_eye_picture(c, f, EyeAxis::Top), clip_eye_picture(c, f, EyeAxis::Side), clip_picture(c, f)});
  });
  stage(Stage::Screen, [&](const std::string& f) { return ojson::array({screen_picture(c, f)}); });
  stage(Stage::Raster, [&](const std::string& f) {
    ojson list = ojson::array({raster_picture(c, f)});
    Area a;
    if (window_area(c, a)) list.push_back(window_picture(c, f, a));
    return list;
  });
  stage(Stage::Depth, [&](const std::string& f) { return ojson::array({depth_picture(c, f)}); });
  stage(Stage::Shade, [&](const std::string& f) { return ojson::array({shade_picture(c, f)}); });
  for (const Task& t : tasks) std::filesystem::create_directories(rec.dir() + "/" + rec.stage(t.stage)->json_name());
  for_each_task(tasks.size(), false, [&](size_t i) { tasks[i].pictures = tasks[i].draw(rec.stage(tasks[i].stage)->json_name()); });
  for (Task& t : tasks) rec.stage(t.stage)->set("pictures", std::move(t.pictures));
}

}  // namespace pt
