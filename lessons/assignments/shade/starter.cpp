// Assignment: shading (E21, E22, E24, E25). Replace each TODO; keep the functions' signatures
// and what they put in the witness (pipeline/witness.h) and in E24's terms (ReflectionTerms,
// pipeline/reflection.h): the trace's records are written from them, and the grader compares
// them with the reference's, field by field. Build it in your kit,
// where this file is shade.cpp at the top: cmake -S . -B build && cmake --build build && ./grade.sh
// run See lessons/assignments/shade/README.md for what is graded.
//
// What this file does, once done:
//   flat (E25): the Phong reflection model (E24) once per polygon, at its centroid;
//   Gouraud (E20, E21): E24 at the vertices (the world stage did that), intensities interpolated
//   along the span; Phong (E22): normals (and positions) interpolated, normalised, E24 at every
//   pixel.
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
//   A = ka I_amb + sum over lights of Ii kd max(0, N.L),  S = sum over lights of Ii ks max(0,
//   R.V)^n,
// L, V unit vectors from P towards the light (a point light: its position - P; a directional one:
// minus its direction) and the eye, R = 2 (N.L) N - L, the specular term 0 where N.L <= 0 or
// R.V <= 0. When `terms` is given, fill it as the reference does (the grader compares them):
// P, N, V, the material's ka, kd, ks and n, I_amb and ka_I_amb, one LightTerms per light that is
// not ambient (in the scene's order), and A and S.
// The starter gives the ambient term alone, so everything is dim and flat.
Reflection reflection(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N,
                      const dvec3& E, ReflectionTerms* terms = nullptr) {
  dvec3 ambient(0.0);
  for (const Light& l : scene.lights)
    if (l.type == Light::Ambient) ambient += l.intensity;
  Reflection r;
  r.A = m.ka * ambient;
  if (terms) *terms = {P, N, E - P, m.ka, m.kd, m.ks, m.n, ambient, m.ka * ambient, {}, r.A, r.S};
  return r;
}

// What a drawn polygon needs at every pixel.
struct PolygonShading {
  Shading model = Shading::None;
  const Material* material = nullptr;
  Reflection flat;         // E25: A and S at the centroid
  bool per_pixel = false;  // false: one colour for the whole polygon
  dvec3 colour{0.0};       // when !per_pixel
};

class Shader {
 public:
  Shader(const Scene& scene, const WorldOut& world, const ScreenOut& screen,
         const RasterOut& raster, ShadeWitness* witness)
      : scene_(scene), world_(world), screen_(screen), raster_(raster), a_(raster.layout) {
    polys_.resize(screen.size());
    for (uint32_t k = 0; k < screen.size(); ++k) setup(k, witness);
  }

  // The colour of span si's fragment at pixel column i; with `note`, everything that went in.
  dvec3 colour(uint32_t si, int32_t i, ShadeFragment* note) const {
    const Span& s = raster_.spans[si];
    const PolygonShading& ps = polys_[s.polygon];
    if (!ps.per_pixel && !note) return ps.colour;
    double v[kMaxValues];
    interpolate_at(raster_, si, i, v);
    const dvec2 uv = a_.uv >= 0 ? dvec2(v[a_.uv], v[a_.uv + 1]) : dvec2(0.0);
    const dvec3 C = surface_colour(*ps.material, uv);
    dvec3 I;
    switch (ps.model) {
      case Shading::None: I = C; break;
      case Shading::Flat: I = ps.flat.I(C); break;
      case Shading::Gouraud:
        I = a_.I >= 0 && !ps.material->texture ? dvec3(v[a_.I], v[a_.I + 1], v[a_.I + 2])
                                               : C * dvec3(v[a_.A], v[a_.A + 1], v[a_.A + 2]) +
                                                     dvec3(v[a_.S], v[a_.S + 1], v[a_.S + 2]);
        break;
      case Shading::Phong: {
        const dvec3 N(v[a_.N], v[a_.N + 1], v[a_.N + 2]), P(v[a_.P], v[a_.P + 1], v[a_.P + 2]);
        // TODO (E22): the interpolated normal is shorter than 1 between the vertices: normalise it
        // (unit_or_zero in transforms.h) before E24. The starter does not.
        I = reflection(scene_, *ps.material, P, N, scene_.camera.eye,
                       note ? &note->reflection : nullptr)
                .I(C);
        if (note) note->phong = true, note->N_interpolated = N;
        break;
      }
    }
    if (note) {  // what the trace shows of this fragment (given)
      note->span = si, note->i = i, note->model = ps.model, note->C = C, note->uv = uv, note->I = I;
      std::copy_n(v, raster_.stride, note->values.begin());
    }
    return I;
  }

  // The shading models of the polygons drawn, and whether any interpolates values along its
  // spans, for the trace's header (given).
  void drawn(ShadeWitness& w) const {
    for (const PolygonShading& p : polys_) {
      w.drawn[int(p.model)] = true;
      w.interpolated |= (p.per_pixel && p.model != Shading::Flat) || p.material->texture != nullptr;
    }
  }

 private:
  void setup(uint32_t k, ShadeWitness* witness) {
    const uint32_t id = screen_.ids[k];
    const Object& obj = scene_.objects[world_.topology.object[id]];
    PolygonShading& ps = polys_[k];
    ps.material = &obj.material;
    ps.model = scene_.shading_of(obj);  // None where E24 has no light
    ps.per_pixel =
        obj.material.texture || ps.model == Shading::Gouraud || ps.model == Shading::Phong;
    const bool traced = witness && witness->filter.polygon(id);
    ShadePolygon note(id);  // what the trace shows of this polygon (given)
    if (ps.model == Shading::Flat)
      ps.flat = reflection(scene_, obj.material, world_.centroids[id], world_.face_normals[id],
                           scene_.camera.eye, traced ? &note.flat : nullptr);
    if (!ps.per_pixel)
      ps.colour = ps.model == Shading::Flat ? ps.flat.I(obj.material.colour) : obj.material.colour;
    if (!traced) return;
    note.model = ps.model, note.per_pixel = ps.per_pixel, note.colour = ps.colour;
    witness->polygons.push_back(std::move(note));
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
// Given.
void witness_window(const Shader& shader, const RasterOut& raster, const ScreenOut& screen,
                    const DepthOut& depth, ShadeWitness& w) {
  for (uint32_t si = 0; si < raster.spans.size(); ++si) {
    const Span& s = raster.spans[si];
    if (!w.filter.polygon(screen.ids[s.polygon]) || !w.filter.window_overlaps(s.first, s.last, s.y))
      continue;
    for (int32_t i = s.first; i <= s.last; ++i) {
      if (!w.filter.pixel(i, s.y)) continue;
      ShadeFragment& f = w.fragments.emplace_back();
      shader.colour(si, i, &f);
      f.visible = depth.owner[size_t(s.y) * depth.width + i] == int32_t(si);
    }
  }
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
Frame shade_stage(const Scene& scene, const Plan& /*plan*/, const WorldOut& world,
                  const ScreenOut& screen, const RasterOut& raster, const DepthOut& depth,
                  ShadeWitness* witness, Frame /*reuse*/) {
  const Shader shader(scene, world, screen, raster, witness);
  Frame f;
  f.width = depth.width, f.height = depth.height;
  f.rgb.resize(size_t(f.width) * f.height * 3);
  for (size_t p = 0; p < depth.owner.size(); ++p) {
    const int32_t si = depth.owner[p];
    const dvec3 c =
        si < 0 ? scene.background : shader.colour(uint32_t(si), int32_t(p % f.width), nullptr);
    f.rgb[3 * p] = float(c.r), f.rgb[3 * p + 1] = float(c.g), f.rgb[3 * p + 2] = float(c.b);
  }
  f.depth = depth.z;
  if (witness) {
    shader.drawn(*witness);
    if (witness->filter.window) witness_window(shader, raster, screen, depth, *witness);
  }
  return f;
}

}  // namespace pt
