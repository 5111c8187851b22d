// Step 8: the colour of every pixel. Flat shading (E25): one evaluation of the Phong
// reflection model (E24) per polygon, at its centroid, with its face normal.
#include <algorithm>
#include <cmath>

#include "pipeline/stages.h"
#include "pipeline/transforms.h"

namespace pt {
namespace {

struct Reflection {
  dvec3 I;
  ojson terms;
};

// E24 at point P with unit normal N, seen from the eye at E.
Reflection phong_model(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N, const dvec3& E, bool trace) {
  // A surface point at the eye (an edge-on polygon) or at a light has no direction to it:
  // take the normal, rather than normalising a zero vector into NaN.
  auto unit = [&](const dvec3& v) { return glm::length(v) > 0 ? glm::normalize(v) : N; };
  const dvec3 V = unit(E - P);
  dvec3 ambient(0.0);
  for (const Light& l : scene.lights)
    if (l.type == Light::Ambient) ambient += l.intensity;
  Reflection r{m.ka * m.colour * ambient, nullptr};
  ojson lights;  // null, and allocation-free, unless traced
  for (const Light& l : scene.lights) {
    if (l.type == Light::Ambient) continue;
    const dvec3 L = l.type == Light::Point ? unit(l.position - P) : -l.direction;
    const double NL = glm::dot(N, L);
    const dvec3 R = 2.0 * NL * N - L;
    const double RV = glm::dot(R, V);
    const dvec3 diffuse = l.intensity * m.kd * m.colour * std::max(0.0, NL);
    // The specular term is 0 where the light is behind the surface (N.L <= 0).
    // (and where R.V <= 0: pow(0, 0) would otherwise be 1 for n = 0)
    const dvec3 specular = NL > 0 && RV > 0 ? l.intensity * m.ks * std::pow(RV, m.n) : dvec3(0.0);
    r.I += diffuse + specular;
    if (trace)
      lights.push_back({{"L", arr(L)}, {"N_dot_L", NL}, {"R", arr(R)}, {"R_dot_V", RV},
                        {"diffuse", arr(diffuse)}, {"specular", arr(specular)}});
  }
  if (trace) r.terms = {{"N", arr(N)}, {"V", arr(V)}, {"ambient", arr(m.ka * m.colour * ambient)}, {"lights", lights.is_null() ? ojson::array() : lights}};
  return r;
}

}  // namespace

Frame shade_stage(const Scene& scene, const Plan& plan, const WorldOut& world, const ScreenOut& screen,
                  const RasterOut& raster, const DepthOut& depth, StageLog* log) {
  // One colour per drawn polygon (E25), then every pixel takes its owner's colour.
  std::vector<dvec3> colour(screen.size());
  for (uint32_t k = 0; k < screen.size(); ++k) {
    const uint32_t id = screen.ids[k];
    const Material& m = scene.objects[world.topology.object[id]].material;
    const bool traced = log && log->polygon(id);
    if (!plan.lighting) {
      colour[k] = m.colour;
      if (traced) log->add({{"polygon", id}, {"colour", arr(m.colour)}, {"why", "unlit: the material colour as it is"}});
      continue;
    }
    Reflection r = phong_model(scene, m, world.centroids[id], world.face_normals[id], scene.camera.eye, traced);
    colour[k] = r.I;
    if (traced) {
      ojson rec = {{"polygon", id}, {"eq", "E25"}, {"model", "E24"}, {"at", "centroid"}, {"P", arr(world.centroids[id])}};
      for (auto it = r.terms.begin(); it != r.terms.end(); ++it) rec[it.key()] = it.value();
      rec["I"] = arr(r.I);
      log->add(rec);
    }
  }
  Frame f;
  f.width = depth.width, f.height = depth.height;
  f.rgb.resize(size_t(f.width) * f.height * 3);
  for (size_t p = 0; p < depth.owner.size(); ++p) {
    const dvec3 c = depth.owner[p] < 0 ? scene.background : colour[raster.spans[depth.owner[p]].polygon];
    f.rgb[3 * p] = float(c.r), f.rgb[3 * p + 1] = float(c.g), f.rgb[3 * p + 2] = float(c.b);
  }
  f.depth = depth.z;
  if (log) {
    log->set("eq", plan.lighting ? ojson::array({"E24", "E25"}) : ojson::array());
    log->set("shading", plan.lighting ? to_string(scene.shading) : "unlit");
  }
  return f;
}

}  // namespace pt
