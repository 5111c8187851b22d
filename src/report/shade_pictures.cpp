// The shade stage's picture: E24's terms panel by panel, summed to the frame (E21, E22, E25).
#include "report/picture_context.h"

#include "pipeline/reflection.h"
#include "pipeline/stages.h"

namespace pt {
namespace pictures {

// ---------------------------------------------------------------------------------- shade

Shading model_of(const Context& c, uint32_t id) {
  return c.scene.shading_of(c.scene.objects[c.s.world.topology.object[id]]);
}

// E24's three terms, intensities before the colour C multiplies: I = C (ambient + diffuse) +
// specular.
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
      // as the world stage evaluates E24 at the vertex
      const Terms e = terms_at(c.scene, mat, P, N);
      double* a = &w.attributes[size_t(v) * layout.count];
      for (int q = 0; q < 3; ++q)
        a[q] = N[q], a[3 + q] = P[q], a[6 + q] = e.t[0][q], a[9 + q] = e.t[1][q],
        a[12 + q] = e.t[2][q];
    }
  }
  Plan plan = c.plan;
  plan.attributes = layout;
  const ClipOut clip = clip_stage(c.scene, plan, w, c.s.eye, c.s.cull, nullptr);
  const ScreenOut screen = screen_stage(c.scene, clip);  // views clip's polygons
  RasterOut r = raster_stage(c.scene, screen, nullptr);
  if (r.spans.size() != c.s.raster.spans.size())
    throw std::logic_error(
        "pictures: carried spans differ from the frame's; this is a bug in pipetrace");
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
  // as shade_layout
  for (uint32_t id : c.polygons())
    sp.gouraud |= model_of(c, id) == Shading::Gouraud, sp.lit |= model_of(c, id) != Shading::None;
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
    // E25
    if (model == Shading::Flat)
      as_shaded = terms_at(c.scene, mat, c.s.world.centroids[id], c.s.world.face_normals[id]);
    if (model == Shading::Phong) {  // E22: N and P interpolated, N normalised, E24 here
      interpolate_at(r, uint32_t(si), i, v);
      as_shaded =
          terms_at(c.scene, mat, dvec3(v[r.layout.P], v[r.layout.P + 1], v[r.layout.P + 2]),
                   unit_or_zero(dvec3(v[r.layout.N], v[r.layout.N + 1], v[r.layout.N + 2])));
    }
    if (model == Shading::Gouraud) {  // E21: each term interpolated, as I is
      interpolate_at(carried, uint32_t(si), i, v);
      for (int k = 0; k < 3; ++k) as_shaded.t[k] = dvec3(v[6 + 3 * k], v[7 + 3 * k], v[8 + 3 * k]);
      const Terms here =
          terms_at(c.scene, mat, dvec3(v[3], v[4], v[5]), unit_or_zero(dvec3(v[0], v[1], v[2])));
      dvec2 uv(0.0);
      if (mat.texture)
        interpolate_at(r, uint32_t(si), i, v), uv = dvec2(v[r.layout.uv], v[r.layout.uv + 1]);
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
  return {std::max(0, a.x0 - 2), std::max(0, a.y0 - 2), std::min(W, a.x1 + 2),
          std::min(H, a.y1 + 2)};
}

std::vector<float> crop(const std::vector<float>& rgb, int W, const Area& a) {
  std::vector<float> out;
  for (int j = a.y0; j < a.y1; ++j)
    out.insert(out.end(), rgb.begin() + (size_t(j) * W + a.x0) * 3,
               rgb.begin() + (size_t(j) * W + a.x1) * 3);
  return out;
}

const char* shade_panel_name(int k, bool gouraud) {
  const char* names[8] = {"ambient  ka I_amb",
                          "diffuse  sum Ii kd max(0, N.L)",
                          "specular  sum Ii ks max(0, R.V)^n",
                          "I: the frame",
                          "ambient, E24 at each pixel",
                          "diffuse, E24 at each pixel",
                          "specular, E24 at each pixel",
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
  l.m = std::clamp(std::min((1500 - (l.cols + 1) * kPad) / (l.cols * W),
                            (1300 - l.rows * kLineH) / (l.rows * H)),
                   1, 16);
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
      {Key::Ramp, kWhite,
       "intensity 0 (black) to 1 (white), clamped; each colour channel on its own (white light: grey)"},
      {Key::Cell, kNone, "no E24 here: background, an unlit polygon, or one --polygons leaves out"},
      {Key::Note, kWhite,
       "as shaded: flat at the centroid (E25), Gouraud each term interpolated as I is (E20, E21), Phong per pixel (E22)"},
      {Key::Note, kWhite,
       "scale: 1 image pixel = " + std::to_string(l.m) + " x " + std::to_string(l.m) +
           " picture pixels; shown: pixels " + std::to_string(a.x0) + " to " +
           std::to_string(a.x1 - 1) + " across, " + std::to_string(a.y0) + " to " +
           std::to_string(a.y1 - 1) + " down"}};
  if (l.gouraud)
    keys.insert(
        keys.begin() + 3,
        {Key::Note, kWhite,
         "right: Gouraud polygons with E24 at each pixel instead (N, P interpolated as Phong does, E22)"});
  if (!sp.lit)
    keys.insert(
        keys.begin() + 2,
        {Key::Note, kWhite, "nothing drawn is lit: only I, the colour as it is, has values"});
  Canvas cv = sheet("shade: the reflection model E24 term by term", l.cols * l.pw - kPad,
                    l.rows * l.ph, keys);
  for (int k = 0; k < l.panels(); ++k) {
    const dvec2 p = l.corner(k);
    cv.text(p.x, p.y + kLineH - 4, shade_panel_name(k, l.gouraud), okabe_ito::black);
    cv.image(int(p.x), int(p.y) + kLineH, a.x1 - a.x0, a.y1 - a.y0,
             crop(sp.rgb[size_t(k)], c.scene.width, a), l.m);
  }
  return save(
      cv, c, folder, "terms.png",
      "E24 term by term: ambient, diffuse (N.L), specular and I at every visible pixel; for Gouraud also E24 evaluated per pixel, to compare");
}

}  // namespace pictures

using namespace pictures;

Mapping shade_mapping(const Scene& scene, const Plan& plan, const StageOutputs& stages,
                      const TraceFilter& filter, int panel) {
  static const Frame no_frame;
  const ShadeLayout l =
      shade_layout(Context{scene, plan, stages, no_frame, filter, "", dmat4(1.0)});
  const dvec2 p = l.corner(panel);
  return {p.x - l.m * l.a.x0, p.y + kLineH - l.m * l.a.y0, double(l.m), double(l.m)};
}

}  // namespace pt
