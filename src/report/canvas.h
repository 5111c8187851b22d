// The drawing surface of every picture: a white Canvas drawn on only through OpenImageIO's
// ImageBufAlgo (render_line, render_box, render_text, in the image module), with the sheet every
// picture is laid out on (a title, the drawing, a legend of keys) and the labels that keep out of
// each other's way.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "frame/image_module.h"
#include "report/pictures.h"

namespace pt::pictures {

// ---------------------------------------------------------------------------------- layout

constexpr int kPad = 16;  // around the drawing
// the title line above the drawing; the drawing starts at (kPad, kTitleH)
constexpr int kTitleH = 40;
constexpr int kLineH = 18;  // one legend line
constexpr int kFont = 13;   // labels and legend
constexpr int kMinWidth = 820;
constexpr int kMaxLabels = 100;       // polygon ids are written when at most this many are drawn
constexpr int kMaxVertexLabels = 60;  // the screen picture's vertex labels likewise
constexpr Rgb kGrid{222, 222, 222}, kGridText{110, 110, 110}, kAxis{160, 160, 160},
    kDark{70, 70, 70};
inline const Rgb kNone = tint(okabe_ito::yellow, 45);  // shade: no E24 here

inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// 1, 2 or 5 times a power of ten, at least x: a grid step a reader can add up.
inline double nice_step(double x) {
  if (!(x > 0) || !std::isfinite(x)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double k : {1.0, 2.0, 5.0, 10.0})
    if (k * p >= x) return k * p;
  return 10 * p;
}

// The font: the file itself when it is where Debian puts it (a name is looked up on every call).
inline const std::string& font() {
  static const std::string f = [] {
    for (const char* p :
         {"/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
          "/usr/share/fonts/TTF/DejaVuSansMono.ttf", "/usr/local/share/fonts/DejaVuSansMono.ttf"})
      if (std::filesystem::exists(p)) return std::string(p);
    return std::string("DejaVuSansMono");
  }();
  return f;
}

// Liang-Barsky: the part of segment ab inside [x0, x1] x [y0, y1]; false if none.
inline bool clip_segment(dvec2& a, dvec2& b, double x0, double y0, double x1, double y1) {
  if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y))
    return false;
  const dvec2 d = b - a;
  double t0 = 0, t1 = 1;
  auto side = [&](double p, double q) {  // inside where p t <= q
    if (p == 0) return q >= 0;
    const double r = q / p;
    if (p < 0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
    return t0 <= t1;
  };
  if (!side(-d.x, a.x - x0) || !side(d.x, x1 - a.x) || !side(-d.y, a.y - y0) ||
      !side(d.y, y1 - a.y))
    return false;
  b = a + t1 * d, a = a + t0 * d;
  return true;
}

// ---------------------------------------------------------------------------------- canvas

// An RGB picture, white, drawn on only through ImageBufAlgo. Everything but text is kept inside
// the clip rectangle (the drawing area, once the sheet has drawn its title and legend).
class Canvas {
 public:
  Canvas(int w, int h)
      : buf_(image_module().surface(w, h, f(kWhite))), w_(w), h_(h), roi_{0, w, 0, h} {}

  void clip(int x, int y, int w, int h) { roi_ = {x, x + w, y, y + h}; }

  // Does the box of pixels i0..i1, j0..j1 meet the clip rectangle? OIIO's render_box asserts
  // (and aborts) on a box wholly outside its ROI: a label beside the title area is such a box.
  bool meets_clip(int i0, int j0, int i1, int j1) const {
    return i1 >= roi_.x0 && i0 < roi_.x1 && j1 >= roi_.y0 && j0 < roi_.y1;
  }

  void line(dvec2 a, dvec2 b, Rgb c, int width = 1, bool dashed = false) {
    if (!clip_segment(a, b, roi_.x0, roi_.y0, roi_.x1 - 1e-6, roi_.y1 - 1e-6)) return;
    const double len = glm::length(b - a);
    if (!dashed || len == 0) return solid(a, b, c, width);
    const dvec2 d = (b - a) / len;
    // 7 on, 5 off
    for (double s = 0; s < len; s += 12) solid(a + d * s, a + d * std::min(len, s + 7), c, width);
  }

  // Picture pixels floor(x0) .. floor(x1) - 1 across, likewise down: the square [x0, x1) x [y0,
  // y1).
  void box(double x0, double y0, double x1, double y1, Rgb c, bool fill = true) {
    const int i0 = int(std::floor(x0)), j0 = int(std::floor(y0)), i1 = int(std::floor(x1)) - 1,
              j1 = int(std::floor(y1)) - 1;
    if (i1 >= i0 && j1 >= j0 && meets_clip(i0, j0, i1, j1))
      buf_->box(i0, j0, i1, j1, f(c), fill, roi_);
  }

  // A square mark of side 2 half + 1 centred on the picture pixel holding p.
  void mark(dvec2 p, int half, Rgb c, bool fill) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6)
      return;
    const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
    if (meets_clip(x - half, y - half, x + half, y + half))
      buf_->box(x - half, y - half, x + half, y + half, f(c), fill, roi_);
  }

  void text(double x, double y, const std::string& s, Rgb c, int size = kFont,
            AlignX ax = AlignX::Left, AlignY ay = AlignY::Baseline) {
    // OIIO's render_text asserts on text anchored off the picture (a vertex projected from
    // just in front of the eye lands far outside): such a label is not drawn.
    if (!(x >= 0 && y >= 0 && x < w_ && y < h_)) return;
    const std::string error =
        buf_->text(int(std::floor(x)), int(std::floor(y)), s, size, font(), f(c), ax, ay, roi_);
    if (!error.empty())
      throw std::runtime_error(
          "pictures: cannot draw text with the font DejaVuSansMono (" + error +
          "); install the Debian package fonts-dejavu-core (tools/deps does), or trace with --no-pictures");
  }

  // Text centred on p, on a white box that keeps it readable over lines.
  void label(dvec2 p, const std::string& s, Rgb c, int size = kFont) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6)
      return;
    const dvec2 e = label_size(s, size);
    box(p.x - e.x / 2, p.y - e.y / 2, p.x + e.x / 2, p.y + e.y / 2, kWhite);
    text(p.x, p.y, s, c, size, AlignX::Center, AlignY::Center);
  }
  // A label's box: DejaVu Sans Mono is 0.6 em a character.
  static dvec2 label_size(const std::string& s, int size = kFont) {
    return {0.61 * size * double(s.size()) + 4, size + 2.0};
  }

  // An image of w x h linear RGB floats, each pixel an m x m square, top-left corner at (x, y).
  void image(int x, int y, int w, int h, const std::vector<float>& rgb, int m) {
    buf_->image(x, y, w, h, rgb.data(), m);
  }

  // 8-bit RGB as drawn, the bytes depending on the pixels only.
  void save(const std::string& path) const {
    const std::string error = buf_->save(path);
    if (!error.empty()) throw std::runtime_error(path + ": cannot write the picture: " + error);
  }

 private:
  static std::array<float, 3> f(Rgb c) { return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f}; }

  void solid(dvec2 a, dvec2 b, Rgb c, int width) {
    const bool steep = std::abs(b.y - a.y) > std::abs(b.x - a.x);
    for (int k = -(width - 1) / 2; k <= width / 2; ++k) {  // thicker lines: copies side by side
      const int dx = steep ? k : 0, dy = steep ? 0 : k;
      buf_->line(int(std::floor(a.x)) + dx, int(std::floor(a.y)) + dy, int(std::floor(b.x)) + dx,
                 int(std::floor(b.y)) + dy, f(c), roi_);
    }
  }

  std::unique_ptr<ImageSurface> buf_;
  int w_, h_;
  Roi roi_;
};

// Labels that do not cover one another: each goes to the first free spot of a few around its
// point (above, below, right, left, ...), or above it when none is free.
class Labels {
 public:
  // With `centred`, the point itself is tried first (a polygon's id at its centre).
  void add(Canvas& cv, dvec2 p, const std::string& s, Rgb c, bool centred = false) {
    const dvec2 e = Canvas::label_size(s);
    const double dx = e.x / 2 + 6, dy = e.y / 2 + 5;
    const dvec2 spots[] = {{0, 0},     {0, -dy}, {0, dy},   {dx, 0},      {-dx, 0},   {dx, -dy},
                           {-dx, -dy}, {dx, dy}, {-dx, dy}, {0, -3 * dy}, {0, 3 * dy}};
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
      if (std::abs(q.x - at.x) < (e.x + f.x) / 2 && std::abs(q.y - at.y) < (e.y + f.y) / 2)
        return false;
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

inline void draw_key(Canvas& c, int y, const Key& k) {
  const double x = kPad, mid = y + kLineH / 2.0;
  switch (k.kind) {
    case Key::Line: c.line({x, mid}, {x + 28, mid}, k.colour, 2); break;
    case Key::Dashed: c.line({x, mid}, {x + 28, mid}, k.colour, 2, true); break;
    case Key::Cell:
      c.box(x + 6, mid - 6, x + 22, mid + 7, k.colour),
          c.box(x + 6, mid - 6, x + 22, mid + 7, kAxis, false);
      break;
    case Key::Square: c.mark({x + 14, mid}, 4, k.colour, false); break;
    case Key::Dot: c.mark({x + 14, mid}, 2, k.colour, true); break;
    case Key::Slash: c.line({x + 8, mid + 6}, {x + 20, mid - 6}, k.colour, 2); break;
    case Key::Backslash: c.line({x + 8, mid - 6}, {x + 20, mid + 6}, k.colour, 2); break;
    case Key::Cross:
      c.line({x + 8, mid + 6}, {x + 20, mid - 6}, k.colour, 2),
          c.line({x + 8, mid - 6}, {x + 20, mid + 6}, k.colour, 2);
      break;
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
inline Canvas sheet(const std::string& title, int dw, int dh, const std::vector<Key>& keys) {
  const int w = std::max(dw + 2 * kPad, kMinWidth),
            h = kTitleH + dh + kPad + int(keys.size()) * kLineH + kPad;
  Canvas c(w, h);
  c.text(kPad, 26, title, okabe_ito::black, 15);
  c.box(kPad - 1, kTitleH - 1, kPad + dw + 1, kTitleH + dh + 1, kAxis, false);
  int y = kTitleH + dh + kPad / 2;
  for (const Key& k : keys) draw_key(c, y, k), y += kLineH;
  c.clip(kPad, kTitleH, dw, dh);
  return c;
}

}  // namespace pt::pictures
