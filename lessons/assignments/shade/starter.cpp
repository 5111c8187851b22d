// Assignment: shading (E21, E22, E24, E25). Replace each TODO; keep the functions' signatures
// and the trace records they write (the grader compares your records with the reference's, field
// by field). Build it in your kit,
// where this file is shade.cpp at the top: cmake -S . -B build && cmake --build build && ./grade.sh run
// See lessons/assignments/shade/README.md for what is graded.
//
// What this file does, once done:
//   flat (E25): the Phong reflection model (E24) once per polygon, at its centroid;
//   Gouraud (E20, E21): E24 at the vertices (the world stage did that), intensities interpolated along the span;
//   Phong (E22): normals (and positions) interpolated, normalised, E24 at every pixel.
// As it is, this starter's E24 gives only the ambient term, and nothing is interpolated along a
// span: every polygon is dim, and Gouraud and Phong polygons show stripes.
#include <algorithm>
#include <cmath>

#include "pipeline/reflection.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// TODO (E24): the Phong reflection model at world point P with unit normal N, seen from the
// eye E, split by what multiplies the surface colour C (I = C A + S, see reflection.h):
//   A = ka I_amb + sum over lights of Ii kd max(0, N.L),  S = sum over lights of Ii ks max(0, R.V)^n,
// L, V unit vectors from P towards the light (a point light: its position - P; a directional one:
// minus its direction) and the eye, R = 2 (N.L) N - L, the specular term 0 where N.L <= 0 or
// R.V <= 0. When `terms` is given, fill it as the reference does (the grader compares them):
//   {"P", "N", "V", "V_from", "material": {"ka", "kd", "ks", "n"}, "I_amb", "ka_I_amb",
//    "lights": [per light that is not ambient: {"type": "point" or "directional", "Ii", "L",
//    "L_from", "N_dot_L", "R", "R_from", "R_dot_V", "kd_Ii_max0_NL", "specular"}], "A", "S", "I_is"}.
// The starter gives the ambient term alone, so everything is dim and flat.
Reflection reflection(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N, const dvec3& E, ojson* terms = nullptr) {
  dvec3 ambient(0.0);
  for (const Light& l : scene.lights)
    if (l.type == Light::Ambient) ambient += l.intensity;
  Reflection r;
  r.A = m.ka * ambient;
  if (terms)
    *terms = {{"P", arr(P)}, {"N", arr(N)}, {"V", arr(E - P)}, {"V_from", "eye - P, normalised"},
              {"material", {{"ka", m.ka}, {"kd", m.kd}, {"ks", m.ks}, {"n", m.n}}}, {"I_amb", arr(ambient)},
              {"ka_I_amb", arr(m.ka * ambient)}, {"lights", ojson::array()}, {"A", arr(r.A)}, {"S", arr(r.S)},
              {"I_is", "C * A + S (E24)"}};
  return r;
}

const char* model_eq(Shading m) {  // the equation a model applies at a pixel (none when unlit)
  switch (m) {
    case Shading::None: return nullptr;
    case Shading::Flat: return "E25";
    case Shading::Gouraud: return "E21";
    case Shading::Phong: return "E22";
  }
  return nullptr;
}

ojson record(uint32_t id, Shading m, const char* name) {
  ojson r = {{"polygon", id}, {"shading", name}};
  if (model_eq(m)) r["eq"] = model_eq(m);
  return r;
}

// The slots a model reads (the plan may carry others for other objects): only these are shown.
Attributes used_by(const Attributes& a, Shading m, bool textured) {
  Attributes u = a;
  if (m != Shading::Gouraud || textured) u.I = -1;
  if (m != Shading::Gouraud || !textured) u.A = u.S = -1;
  if (m != Shading::Phong) u.N = u.P = -1;
  if (!textured) u.uv = -1;
  return u;
}

// What a drawn polygon needs at every pixel.
struct PolygonShading {
  Shading model = Shading::None;
  const Material* material = nullptr;
  Reflection flat;          // E25: A and S at the centroid
  bool per_pixel = false;   // false: one colour for the whole polygon
  dvec3 colour{0.0};        // when !per_pixel
};

class Shader {
 public:
  Shader(const Scene& scene, const WorldOut& world, const ScreenOut& screen, const RasterOut& raster, StageLog* log)
      : scene_(scene), world_(world), screen_(screen), raster_(raster), a_(raster.layout) {
    polys_.resize(screen.size());
    for (uint32_t k = 0; k < screen.size(); ++k) setup(k, log);
  }

  // The colour of span si's fragment at pixel column i; with `trace`, everything that went in.
  dvec3 colour(uint32_t si, int32_t i, ojson* trace) const {
    const Span& s = raster_.spans[si];
    const PolygonShading& ps = polys_[s.polygon];
    if (!ps.per_pixel && !trace) return ps.colour;
    double v[kMax];
    interpolate_at(raster_, si, i, v);
    const dvec2 uv = a_.uv >= 0 ? dvec2(v[a_.uv], v[a_.uv + 1]) : dvec2(0.0);
    const dvec3 C = surface_colour(*ps.material, uv);
    ojson terms;
    dvec3 I;
    switch (ps.model) {
      case Shading::None: I = C; break;
      case Shading::Flat: I = ps.flat.I(C); break;
      case Shading::Gouraud:
        I = a_.I >= 0 && !ps.material->texture ? dvec3(v[a_.I], v[a_.I + 1], v[a_.I + 2])
                                               : C * dvec3(v[a_.A], v[a_.A + 1], v[a_.A + 2]) + dvec3(v[a_.S], v[a_.S + 1], v[a_.S + 2]);
        break;
      case Shading::Phong: {
        const dvec3 N(v[a_.N], v[a_.N + 1], v[a_.N + 2]), P(v[a_.P], v[a_.P + 1], v[a_.P + 2]);
        // TODO (E22): the interpolated normal is shorter than 1 between the vertices: normalise it
        // (unit_or_zero in transforms.h) before E24. The starter does not.
        I = reflection(scene_, *ps.material, P, N, scene_.camera.eye, trace ? &terms : nullptr).I(C);
        if (trace) terms["N_interpolated"] = arr(N), terms["N_length"] = glm::length(N), terms["N_from"] = "interpolated (E22), normalised";
        break;
      }
    }
    if (trace) {
      const uint32_t id = screen_.ids[s.polygon];
      *trace = record(id, ps.model, shading_name(ps.model));
      (*trace)["object"] = world_.topology.object[id];
      const Attributes used = used_by(a_, ps.model, ps.material->texture != nullptr);
      if (used.I >= 0 || used.A >= 0 || used.N >= 0 || used.uv >= 0) {
        // E21 on each value; perspective-correct: on a/w and 1/w, then divided (E26).
        (*trace)["eq_interpolation"] = raster_.perspective ? ojson::array({"E21", "E26"}) : ojson::array({"E21"});
        (*trace)["xs"] = i + 0.5, (*trace)["xa"] = s.xa, (*trace)["xb"] = s.xb;
        (*trace)["values"] = used.named(v);
      }
      if (ps.material->texture) (*trace)["texel"] = arr(C), (*trace)["uv"] = {uv.x, uv.y};
      if (!terms.is_null()) (*trace)["reflection"] = terms;
      (*trace)["colour"] = arr(I);
    }
    return I;
  }

  // The equations and the shading models of the polygons drawn, for the stage's header.
  ojson equations(bool perspective) const {
    bool any[4] = {}, values = false;
    for (const PolygonShading& p : polys_) any[int(p.model)] = true, values |= p.per_pixel && p.model != Shading::Flat;
    for (const PolygonShading& p : polys_) values |= p.material->texture != nullptr;
    ojson eqs = ojson::array();
    if (any[1] || any[2] || any[3]) eqs.push_back("E24");
    if (values) eqs.push_back("E21");  // intensities, normals or texture coordinates along spans
    if (any[3]) eqs.push_back("E22");
    if (any[1]) eqs.push_back("E25");
    if (values && perspective) eqs.push_back("E26");
    return eqs;
  }
  ojson models() const {
    bool any[4] = {};
    for (const PolygonShading& p : polys_) any[int(p.model)] = true;
    ojson m = ojson::array();
    for (Shading k : {Shading::None, Shading::Flat, Shading::Gouraud, Shading::Phong})
      if (any[int(k)]) m.push_back(shading_name(k));
    return m;
  }

 private:
  static constexpr int kMax = 18;  // every Attributes slot, and 1/w

  static const char* shading_name(Shading m) {
    const char* names[] = {"unlit", "flat", "gouraud", "phong"};
    return names[int(m)];
  }

  void setup(uint32_t k, StageLog* log) {
    const uint32_t id = screen_.ids[k];
    const Object& obj = scene_.objects[world_.topology.object[id]];
    PolygonShading& ps = polys_[k];
    ps.material = &obj.material;
    ps.model = scene_.shading_of(obj);  // None where E24 has no light
    ps.per_pixel = obj.material.texture || ps.model == Shading::Gouraud || ps.model == Shading::Phong;
    const bool traced = log && log->polygon(id);
    ojson terms;
    if (ps.model == Shading::Flat)
      ps.flat = reflection(scene_, obj.material, world_.centroids[id], world_.face_normals[id], scene_.camera.eye, traced ? &terms : nullptr);
    if (!ps.per_pixel) ps.colour = ps.model == Shading::Flat ? ps.flat.I(obj.material.colour) : obj.material.colour;
    if (!traced) return;
    ojson rec = record(id, ps.model, shading_name(ps.model));
    if (ps.model == Shading::None) rec["why"] = "unlit: the material (or texel) colour as it is";
    if (ps.model == Shading::Flat) {
      rec["model"] = "E24", rec["at"] = "centroid";
      for (auto it = terms.begin(); it != terms.end(); ++it) rec[it.key()] = it.value();
      rec["N_from"] = "the polygon's face normal (E9's Newell normal, carried by E7)";
    }
    if (ps.model == Shading::Gouraud) rec["why"] = "E24 at each vertex (world stage), I interpolated along edges (E20) and spans (E21)";
    if (ps.model == Shading::Phong) rec["why"] = "N and P interpolated (E20, E21 applied to them), N normalised, E24 at each pixel (E22)";
    if (obj.material.texture) rec["C"] = std::string("the texel colour, per pixel (") + to_string(obj.material.texture->sampling) + " sampling)";
    else rec["C"] = arr(obj.material.colour);
    if (!ps.per_pixel) rec["I"] = arr(ps.colour);
    log->add(rec);
  }

  const Scene& scene_;
  const WorldOut& world_;
  const ScreenOut& screen_;
  const RasterOut& raster_;
  const Attributes& a_;
  std::vector<PolygonShading> polys_;
};

// For the trace's pixel window: every fragment that reached each pixel, shaded as it would be
// had it won, in draw order, marked visible or not (the pixel history of `pipetrace explain`).
void trace_window(const Shader& shader, const RasterOut& raster, const ScreenOut& screen, const DepthOut& depth, StageLog& log) {
  ojson fragments = ojson::array();
  for (uint32_t si = 0; si < raster.spans.size(); ++si) {
    const Span& s = raster.spans[si];
    if (!log.polygon(screen.ids[s.polygon]) || !log.window_overlaps(s.first, s.last, s.y)) continue;
    for (int32_t i = s.first; i <= s.last; ++i) {
      if (!log.pixel(i, s.y)) continue;
      ojson rec;
      shader.colour(si, i, &rec);
      rec["pixel"] = {i, s.y};
      rec["visible"] = depth.owner[size_t(s.y) * depth.width + i] == int32_t(si);
      fragments.push_back(rec);
    }
  }
  log.count(fragments.size());
  log.set("window_fragments", fragments);
}

}  // namespace

// TODO (E21): the attributes of span si at the centre xs = i + 1/2 of pixel column i, from their
// values at the span's ends xa (a) and xb (b): Is = [Ia (xb - xs) + Ib (xs - xa)] / (xb - xa),
// for each of the raster.stride values; then, when raster.perspective (E26), divide each of the
// first raster.layout.count values by the interpolated 1/w (the last one). The starter gives
// every pixel the values at xa.
void interpolate_at(const RasterOut& raster, uint32_t si, int32_t i, double* v) {
  const int n = raster.stride;
  if (n == 0) return;
  const double* a = &raster.attributes[size_t(si) * 2 * n];
  (void)i;
  for (int c = 0; c < n; ++c) v[c] = a[c];
  if (raster.perspective)
    for (int c = 0; c < raster.layout.count; ++c) v[c] /= v[raster.layout.count];
}

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
// The plan is not read: how each object is shaded is the scene's (Scene::shading_of), and the
// values the plan laid out arrive in raster.layout.
Frame shade_stage(const Scene& scene, const Plan& /*plan*/, const WorldOut& world, const ScreenOut& screen,
                  const RasterOut& raster, const DepthOut& depth, StageLog* log, Frame /*reuse*/) {
  const Shader shader(scene, world, screen, raster, log);
  Frame f;
  f.width = depth.width, f.height = depth.height;
  f.rgb.resize(size_t(f.width) * f.height * 3);
  for (size_t p = 0; p < depth.owner.size(); ++p) {
    const int32_t si = depth.owner[p];
    const dvec3 c = si < 0 ? scene.background : shader.colour(uint32_t(si), int32_t(p % f.width), nullptr);
    f.rgb[3 * p] = float(c.r), f.rgb[3 * p + 1] = float(c.g), f.rgb[3 * p + 2] = float(c.b);
  }
  f.depth = depth.z;
  if (log) {
    log->set("eq", shader.equations(raster.perspective));
    log->set("shading", shader.models());
    log->set("interpolation", to_string(scene.interpolation));
    log->set("space", "world: P, N, L, V and R are world-space vectors; the eye is the camera's position");
    log->set("colour", "I = C * A + S per channel (E24); C is the material colour, or the texel colour where there is a texture");
    if (log->filter().window) trace_window(shader, raster, screen, depth, *log);
  }
  return f;
}

}  // namespace pt
