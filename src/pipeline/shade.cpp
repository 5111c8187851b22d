// Step 8: the colour of every pixel, from the polygon that won it in the z-buffer (E19).
//   flat (E25): the Phong reflection model (E24) once per polygon, at its centroid;
//   Gouraud (E20, E21): E24 at the vertices, the intensities interpolated along the span;
//   Phong (E22): normals (and positions) interpolated, normalised, E24 at every pixel.
// Interpolation along a span is E21, on the values the rasterizer left at its ends; when the
// scene asks for perspective-correct interpolation those are a/w and 1/w, divided here (E26).
// A traced run fills a ShadeWitness; records/shade.cpp turns it into the records.
#include <algorithm>
#include <cmath>

#include "base/wide_vectors.h"
#include "pipeline/reflection.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// How an object's polygons are shaded.
struct ObjectShading {
  Shading model = Shading::None;
  const Material* material = nullptr;
  bool per_pixel = false;  // false: one colour for the whole polygon
};

// What a drawn polygon needs at every pixel.
struct PolygonShading {
  ObjectShading how;
  Reflection flat;    // E25: A and S at the centroid
  dvec3 colour{0.0};  // when !how.per_pixel
};

class Shader {
 public:
  Shader(const Scene& scene, const WorldOut& world, const ScreenOut& screen,
         const RasterOut& raster)
      : scene_(scene), world_(world), screen_(screen), raster_(raster), a_(raster.layout) {
    for (const Object& obj : scene.objects) objects_.push_back(object_shading(obj));
  }

  // What polygon k of the screen stage's list needs at every pixel; with `terms`, E25's terms.
  // Made afresh when asked (E25 for a flat one), the same every time. Inlined by force: it is
  // asked once per polygon that is not Gouraud-shaded, and a call would cost more than its work.
  [[gnu::always_inline]] PolygonShading polygon(uint32_t k,
                                                ReflectionTerms* terms = nullptr) const {
    const uint32_t id = screen_.ids[k];
    const Object& obj = scene_.objects[world_.topology.object[id]];
    PolygonShading ps{how(k), {}, {}};
    if (ps.how.model == Shading::Flat)
      ps.flat = reflect(scene_, obj.material, world_.centroids[id], world_.face_normals[id],
                        scene_.camera.eye, terms);
    if (!ps.how.per_pixel)
      ps.colour =
          ps.how.model == Shading::Flat ? ps.flat.I(obj.material.colour) : obj.material.colour;
    return ps;
  }

  // How polygon k of the screen stage's list is shaded: its object's way.
  [[gnu::always_inline]] const ObjectShading& how(uint32_t k) const {
    return objects_[world_.topology.object[screen_.ids[k]]];
  }

  // The colour of span si's fragment at pixel column i, ps being its polygon's; with `note`,
  // everything that went in.
  dvec3 colour(const PolygonShading& ps, uint32_t si, int32_t i, ShadeFragment* note) const {
    if (!ps.how.per_pixel && !note) return ps.colour;
    const Material& material = *ps.how.material;
    double v[kMaxValues];
    interpolate_at(raster_, si, i, v);
    const dvec2 uv = a_.uv >= 0 ? dvec2(v[a_.uv], v[a_.uv + 1]) : dvec2(0.0);
    const dvec3 C = surface_colour(material, uv);
    dvec3 I;
    switch (ps.how.model) {
      case Shading::None: I = C; break;
      case Shading::Flat: I = ps.flat.I(C); break;
      case Shading::Gouraud:
        I = a_.I >= 0 && !material.texture ? dvec3(v[a_.I], v[a_.I + 1], v[a_.I + 2])
                                           : C * dvec3(v[a_.A], v[a_.A + 1], v[a_.A + 2]) +
                                                 dvec3(v[a_.S], v[a_.S + 1], v[a_.S + 2]);
        break;
      case Shading::Phong: {
        const dvec3 N(v[a_.N], v[a_.N + 1], v[a_.N + 2]), P(v[a_.P], v[a_.P + 1], v[a_.P + 2]);
        // E22: the interpolated normal is shorter than 1 between the vertices: normalise it.
        I = reflect(scene_, material, P, unit_or_zero(N), scene_.camera.eye,
                    note ? &note->reflection : nullptr)
                .I(C);
        if (note) note->phong = true, note->N_interpolated = N;
        break;
      }
    }
    if (note) {
      note->span = si, note->i = i, note->model = ps.how.model, note->C = C, note->uv = uv,
      note->I = I;
      std::copy_n(v, raster_.stride, note->values.begin());
    }
    return I;
  }

  // Which shading models the polygons drawn use, and whether any interpolates values along its
  // spans (intensities, normals or texture coordinates: E21), for the stage's header.
  void drawn(ShadeWitness& w) const {
    std::vector<bool> seen(objects_.size());
    for (uint32_t id : screen_.ids) {
      const uint32_t o = world_.topology.object[id];
      if (seen[o]) continue;
      seen[o] = true;
      w.drawn[int(objects_[o].model)] = true;
      w.interpolated |= (objects_[o].per_pixel && objects_[o].model != Shading::Flat) ||
                        objects_[o].material->texture != nullptr;
    }
  }

  // Polygon k as the trace shows it: how it is shaded, and E25's terms when flat.
  ShadePolygon note(uint32_t k) const {
    ShadePolygon p(screen_.ids[k]);
    const PolygonShading ps = polygon(k, &p.flat);
    p.model = ps.how.model, p.per_pixel = ps.how.per_pixel, p.colour = ps.colour;
    return p;
  }

 private:
  ObjectShading object_shading(const Object& obj) const {
    ObjectShading o;
    o.material = &obj.material;
    o.model = scene_.shading_of(obj);
    o.per_pixel = obj.material.texture || o.model == Shading::Gouraud || o.model == Shading::Phong;
    return o;
  }

  const Scene& scene_;
  const WorldOut& world_;
  const ScreenOut& screen_;
  const RasterOut& raster_;
  const Attributes& a_;
  std::vector<ObjectShading> objects_;  // per object of the scene
};

// What the trace shows: the polygons it names, and for its pixel window every fragment that
// reached each pixel, shaded as it would be had it won, in draw order, marked visible or not
// (the pixel history of `pipetrace explain`).
void witness(const Shader& shader, const RasterOut& raster, const ScreenOut& screen,
             const DepthOut& depth, ShadeWitness& w) {
  shader.drawn(w);
  for (uint32_t k = 0; k < screen.size(); ++k)
    if (w.filter.polygon(screen.ids[k])) w.polygons.push_back(shader.note(k));
  if (!w.filter.window) return;
  for (uint32_t si = 0; si < raster.spans.size(); ++si) {
    const Span& s = raster.spans[si];
    if (!w.filter.polygon(screen.ids[s.polygon]) || !w.filter.window_overlaps(s.first, s.last, s.y))
      continue;
    for (int32_t i = s.first; i <= s.last; ++i) {
      if (!w.filter.pixel(i, s.y)) continue;
      ShadeFragment& f = w.fragments.emplace_back();
      shader.colour(shader.polygon(s.polygon), si, i, &f);
      f.visible = depth.owner[size_t(s.y) * depth.width + i] == int32_t(si);
    }
  }
}

// The pixels of span si that it won (E19), in the general case: Shader::colour at each.
[[gnu::noinline]] void shade_span(const Shader& shader, const PolygonShading& ps, const Span& s,
                                  uint32_t si, const int32_t* owner, float* rgb) {
  for (int32_t i = s.first; i <= s.last; ++i)
    if (owner[i] == int32_t(si)) {
      const dvec3 c = shader.colour(ps, si, i, nullptr);
      rgb[3 * i] = float(c.r), rgb[3 * i + 1] = float(c.g), rgb[3 * i + 2] = float(c.b);
    }
}

// E21 at the centre xs = i + 1/2 of pixel column i: Is = [Ia (xb - xs) + Ib (xs - xa)] / (xb - xa),
// for one value with Ia at the span's end xa and Ib at xb. Inline: it is the shade stage's inner
// loop.
[[gnu::always_inline]] inline double e21(const Span& s, int32_t i, double Ia, double Ib) {
  const double xs = i + 0.5;
  return (Ia * (s.xb - xs) + Ib * (xs - s.xa)) / (s.xb - s.xa);
}

// Gouraud's intensity, the common case: E21 at each pixel that the span won, on I alone (a and
// b: I at the span's two ends), pixel by pixel.
[[gnu::always_inline]] inline void shade_short_span(const Span& s, uint32_t si, const double* a,
                                                    const double* b, const int32_t* owner,
                                                    float* rgb) {
  for (int32_t i = s.first; i <= s.last; ++i) {
    if (owner[i] != int32_t(si)) continue;  // a nearer fragment won this pixel
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = float(e21(s, i, a[c], b[c]));
  }
}

// The same for a long span, in chunks, each loop without a branch so that the compiler
// vectorises it (a lane does one pixel's arithmetic exactly as shade_short_span does): how many
// pixels of the chunk the span won; if any, E21 at all of them into a small buffer; then the
// ones it won copied out, all at once when it won them all. A short span costs more this way
// than it saves.
[[gnu::always_inline]] inline void shade_gouraud_span(const Span& s, uint32_t si, const double* a,
                                                      const double* b, const int32_t* owner,
                                                      float* rgb) {
  constexpr int32_t kShort = 16, kChunk = 64;
  if (s.last - s.first < kShort) return shade_short_span(s, si, a, b, owner, rgb);
  float I[3][kChunk];
  for (int32_t first = s.first; first <= s.last; first += kChunk) {
    const int32_t n = std::min(kChunk, s.last - first + 1);
    const int32_t* won = owner + first;
    int32_t wins = 0;
    for (int32_t k = 0; k < n; ++k) wins += won[k] == int32_t(si);
    if (wins == 0) continue;
    for (int c = 0; c < 3; ++c)
      for (int32_t k = 0; k < n; ++k) I[c][k] = float(e21(s, first + k, a[c], b[c]));
    float* out = rgb + 3 * size_t(first);
    if (wins == n)
      for (int32_t k = 0; k < n; ++k)
        out[3 * k] = I[0][k], out[3 * k + 1] = I[1][k], out[3 * k + 2] = I[2][k];
    else
      for (int32_t k = 0; k < n; ++k)
        if (won[k] == int32_t(si))  // a nearer fragment won the others
          out[3 * k] = I[0][k], out[3 * k + 1] = I[1][k], out[3 * k + 2] = I[2][k];
  }
}

// The background in every pixel, and every pixel's depth. The spans then paint the pixels they
// won over it: one pass of stores costs less than reading each pixel's owner to skip them.
void fill_background(const dvec3& background, const DepthOut& depth, Frame& f) {
  const float bg[3] = {float(background.r), float(background.g), float(background.b)};
  for (size_t p = 0; p < size_t(f.width) * size_t(f.height); ++p)
    f.rgb[3 * p] = bg[0], f.rgb[3 * p + 1] = bg[1], f.rgb[3 * p + 2] = bg[2];
  f.depth.assign(depth.z.begin(), depth.z.end());
}

// The background, then each span's pixels that it won, span by span in draw order. A Gouraud
// polygon's spans need only its object's way of shading and the span's two intensities; the
// polygon's whole PolygonShading (E25's terms and all) is made only for the other models, whose
// spans go through Shader::colour. On one thread, as the z-buffer (depth.cpp says why).
PT_WIDE_VECTORS void shade_spans(const Shader& shader, const dvec3& background,
                                 const RasterOut& raster, const DepthOut& depth, Frame& f) {
  fill_background(background, depth, f);
  const Span* spans = raster.spans.data();
  const size_t count = raster.spans.size(), width = size_t(f.width), stride = size_t(raster.stride);
  // span si's values: [2 si stride], [(2 si + 1) stride]
  const double* attributes = raster.attributes.data();
  // the plan carries I (>= 0) wherever a polygon is Gouraud-shaded untextured
  const int I = raster.layout.I;
  const int32_t* owner = depth.owner.data();
  float* rgb = f.rgb.data();
  uint32_t current = UINT32_MAX;  // the polygon `ps` is for: spans come polygon by polygon
  PolygonShading ps;
  bool gouraud = false;
  for (uint32_t si = 0; si < count; ++si) {
    const Span& s = spans[si];
    if (s.polygon != current) {  // a Gouraud polygon needs no more than its object's way
      const ObjectShading& how = shader.how(s.polygon);
      gouraud = how.model == Shading::Gouraud && !how.material->texture && !raster.perspective;
      if (!gouraud) ps = shader.polygon(s.polygon);
      current = s.polygon;
    }
    const size_t row = size_t(s.y) * width;
    if (gouraud) {
      const double* a = attributes + 2 * si * stride + size_t(I);
      shade_gouraud_span(s, si, a, a + stride, owner + row, rgb + 3 * row);
    } else
      shade_span(shader, ps, s, si, owner + row, rgb + 3 * row);
  }
}

}  // namespace

// E21 at the pixel centre for every value; perspective-correct values are then divided by the
// interpolated 1/w (E26).
void interpolate_at(const RasterOut& raster, uint32_t si, int32_t i, double* v) {
  const Span& s = raster.spans[si];
  const int n = raster.stride;
  if (n == 0) return;
  const double* a = &raster.attributes[size_t(si) * 2 * n];
  const double* b = a + n;
  for (int c = 0; c < n; ++c) v[c] = e21(s, i, a[c], b[c]);
  if (raster.perspective)
    for (int c = 0; c < raster.layout.count; ++c) v[c] /= v[raster.layout.count];
}

// The plan is not read: how each object is shaded is the scene's (Scene::shading_of), and the
// values the plan laid out arrive in raster.layout.
Frame shade_stage(const Scene& scene, const Plan& /*plan*/, const WorldOut& world,
                  const ScreenOut& screen, const RasterOut& raster, const DepthOut& depth,
                  ShadeWitness* w, Frame f) {
  if constexpr (!kTracing) w = nullptr;  // tracing compiled out: the traced branches below go too
  const Shader shader(scene, world, screen, raster);
  f.width = depth.width, f.height = depth.height;
  f.rgb.resize(size_t(f.width) * f.height * 3);
  shade_spans(shader, scene.background, raster, depth, f);
  if (w) witness(shader, raster, screen, depth, *w);
  return f;
}

}  // namespace pt
