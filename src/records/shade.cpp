// The shade stage's records, from its witness (the stage itself: pipeline/shade.cpp).
#include "records/records.h"

namespace pt {
namespace {

const char* shading_name(Shading m) {
  const char* names[] = {"unlit", "flat", "gouraud", "phong"};
  return names[int(m)];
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

ojson record(uint32_t id, Shading m) {
  ojson r = {{"polygon", id}, {"shading", shading_name(m)}};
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

ojson polygon_json(const Object& obj, const ShadePolygon& p) {
  ojson rec = record(p.id, p.model);
  if (p.model == Shading::None) rec["why"] = "unlit: the material (or texel) colour as it is";
  if (p.model == Shading::Flat) {
    rec["model"] = "E24", rec["at"] = "centroid";
    const ojson terms = reflection_json(p.flat);
    for (auto it = terms.begin(); it != terms.end(); ++it) rec[it.key()] = it.value();
    rec["N_from"] = "the polygon's face normal (E9's Newell normal, carried by E7)";
  }
  if (p.model == Shading::Gouraud)
    rec["why"] =
        "E24 at each vertex (world stage), I interpolated along edges (E20) and spans (E21)";
  if (p.model == Shading::Phong)
    rec["why"] =
        "N and P interpolated (E20, E21 applied to them), N normalised, E24 at each pixel (E22)";
  if (obj.material.texture)
    rec["C"] = std::string("the texel colour, per pixel (") +
               to_string(obj.material.texture->sampling) + " sampling)";
  else
    rec["C"] = arr(obj.material.colour);
  if (!p.per_pixel) rec["I"] = arr(p.colour);
  return rec;
}

ojson fragment_json(const Object& obj, uint32_t object, uint32_t id, const RasterOut& raster,
                    const ShadeFragment& f) {
  const Span& s = raster.spans[f.span];
  ojson rec = record(id, f.model);
  rec["object"] = object;
  const Attributes used = used_by(raster.layout, f.model, obj.material.texture != nullptr);
  if (used.I >= 0 || used.A >= 0 || used.N >= 0 || used.uv >= 0) {
    // E21 on each value; perspective-correct: on a/w and 1/w, then divided (E26).
    rec["eq_interpolation"] =
        raster.perspective ? ojson::array({"E21", "E26"}) : ojson::array({"E21"});
    rec["xs"] = f.i + 0.5, rec["xa"] = s.xa, rec["xb"] = s.xb;
    rec["values"] = used.named(f.values.data());
  }
  if (obj.material.texture) rec["texel"] = arr(f.C), rec["uv"] = {f.uv.x, f.uv.y};
  if (f.phong) {
    ojson terms = reflection_json(f.reflection);
    terms["N_interpolated"] = arr(f.N_interpolated),
    terms["N_length"] = glm::length(f.N_interpolated);
    terms["N_from"] = "interpolated (E22), normalised";
    rec["reflection"] = std::move(terms);
  }
  rec["colour"] = arr(f.I);
  rec["pixel"] = {f.i, s.y};
  rec["visible"] = f.visible;
  return rec;
}

// The equations applied and the shading models of the polygons drawn, for the header.
ojson equations(const ShadeWitness& w, bool perspective) {
  const auto& any = w.drawn;
  ojson eqs = ojson::array();
  if (any[1] || any[2] || any[3]) eqs.push_back("E24");
  // intensities, normals or texture coordinates along spans
  if (w.interpolated) eqs.push_back("E21");
  if (any[3]) eqs.push_back("E22");
  if (any[1]) eqs.push_back("E25");
  if (w.interpolated && perspective) eqs.push_back("E26");
  return eqs;
}
ojson models(const ShadeWitness& w) {
  ojson m = ojson::array();
  for (Shading k : {Shading::None, Shading::Flat, Shading::Gouraud, Shading::Phong})
    if (w.drawn[int(k)]) m.push_back(shading_name(k));
  return m;
}

}  // namespace

void record_shade(const Scene& scene, const WorldOut& world, const ScreenOut& screen,
                  const RasterOut& raster, const ShadeWitness& witness, StageLog& log) {
  const Topology& t = world.topology;
  for (const ShadePolygon& p : witness.polygons)
    log.add(polygon_json(scene.objects[t.object[p.id]], p));
  log.set("eq", equations(witness, raster.perspective));
  log.set("shading", models(witness));
  log.set("interpolation", to_string(scene.interpolation));
  log.set("space",
          "world: P, N, L, V and R are world-space vectors; the eye is the camera's position");
  log.set(
      "colour",
      "I = C * A + S per channel (E24); C is the material colour, or the texel colour where there is a texture");
  if (!log.filter().window) return;
  ojson fragments = ojson::array();
  for (const ShadeFragment& f : witness.fragments) {
    const uint32_t id = screen.ids[raster.spans[f.span].polygon];
    fragments.push_back(fragment_json(scene.objects[t.object[id]], t.object[id], id, raster, f));
  }
  log.count(fragments.size());
  log.set("window_fragments", fragments);
}

}  // namespace pt
