// The world stage's records, from its output and witness (the stage itself: pipeline/world.cpp).
#include <algorithm>
#include <cmath>

#include "records/records.h"
#include "scene/surfaces.h"
#include "scene/transforms.h"

namespace pt {
namespace {

const char* step_eq(const std::string& kind) {
  if (kind == "translate") return "E2";
  if (kind == "scale") return "E3";
  if (kind == "matrix") return "E5";
  return "E4";
}

ojson object_json(const Object& obj, size_t index, const dmat4& world, bool normals) {
  ojson steps = ojson::array();
  for (const TransformStep& s : obj.transform)
    steps.push_back({{"eq", step_eq(s.kind)},
                     {"step", s.kind},
                     {"value", s.value},
                     {"matrix", rows(s.matrix)}});
  ojson rec = {{"object", index},
               {"name", obj.name},
               {"path", obj.path},
               {"parent", obj.parent},
               {"transform", steps},
               {"eq", "E5"},
               {"M_local", rows(obj.local)},
               {"M_world", rows(world)},
               {"det", glm::determinant(dmat3(world))}};
  if (obj.state) {  // E5's time-varying transformation, at this frame
    const AnimationState& st = *obj.state;
    rec["animation"] = {
        {"frame", st.frame},          {"t", st.t},
        {"M_anim", rows(st.matrix)},  {"is", "M_anim = T(t) R(t) S(t); M_local = M_anim * M_still"},
        {"M_still", rows(obj.still)}, {"tracks", st.tracks}};
  }
  if (normals) {
    // E8's cross products against GLM's general inverse: a second method, in the trace.
    const dmat3 by_e8 = normal_matrix(world), by_glm = glm::transpose(glm::inverse(dmat3(world)));
    double diff = 0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) diff = std::max(diff, std::abs(by_e8[c][r] - by_glm[c][r]));
    rec["normal_matrix"] = {{"eq", "E7"},
                            {"via", "E8"},
                            {"matrix", rows(by_e8)},
                            {"glm_inverse_transpose", rows(by_glm)},
                            {"max_difference", diff}};
  }
  return rec;
}

// Where vertex v (index v of its object) got its normal: E23's sum, or the mesh's own by E7.
ojson normal_from(const Object& obj, size_t v, const std::vector<uint32_t>& around) {
  if (obj.normals.empty()) return {{"eq", "E23"}, {"polygons", around}};
  const std::string from =
      obj.surface ? "the surface's exact normal (" +
                        std::string(obj.surface->kind == Surface::Sphere ? "position / radius"
                                                                         : "cross(dS/du, dS/dv)") +
                        "), by the normal matrix"
                  : std::string("the scene's normal, by the normal matrix");
  return {{"eq", "E7"}, {"from", from}, {"model", arr(obj.normals[v])}};
}

// E24 at a Gouraud vertex, with where N came from and what C and I are.
ojson light_json(const Object& obj, const ReflectionTerms& t, const dvec3& normal) {
  ojson j = reflection_json(t);
  const bool textured = obj.material.texture != nullptr;
  j["N_from"] = glm::length(normal) == 0
                    ? "none: no polygon with an area uses this vertex, so N = 0"
                : obj.normals.empty() ? "the vertex normal (E23)"
                                      : "the scene's vertex normal (E7)";
  j["C"] = textured ? ojson("the texel colour, per pixel") : arr(obj.material.colour);
  if (!textured) j["I"] = arr(Reflection{t.A, t.S}.I(obj.material.colour));
  return j;
}

}  // namespace

void record_world(const Scene& scene, const Plan& plan, const WorldOut& out,
                  const WorldWitness& witness, StageLog& log) {
  ojson eqs = {"E1", "E2", "E3", "E4", "E5"};
  if (plan.lighting) eqs.push_back("E7"), eqs.push_back("E8");
  if (plan.vertex_normals) eqs.push_back("E23");
  if (plan.vertex_lighting) eqs.push_back("E24");
  log.set("eq", eqs);
  ojson objects = ojson::array();
  for (size_t o = 0; o < scene.objects.size(); ++o)
    objects.push_back(object_json(scene.objects[o], o, out.matrices[o], plan.lighting));
  log.set("objects", objects);
  // where the normals come from
  if (ojson surfaces = surfaces_json(scene); !surfaces.empty()) log.set("surfaces", surfaces);
  const std::vector<bool> wanted = traced_vertices(out.topology, witness.filter);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    for (size_t v = 0; v < obj.vertices.size(); ++v) {
      const size_t id = out.topology.first_vertex[o] + v;
      if (!wanted[id]) continue;
      ojson rec = {{"vertex", id},
                   {"object", o},
                   {"index", v},
                   {"eq", "E1"},
                   {"model", arr(obj.vertices[v])},
                   {"world", arr(out.positions[id])}};
      if (plan.vertex_normals && glm::length(out.vertex_normals[id]) > 0)
        rec["normal"] = arr(out.vertex_normals[id]),
        rec["normal_from"] = normal_from(obj, v, witness.around[id]);
      if (const auto it = witness.light.find(uint32_t(id)); it != witness.light.end())
        rec["eq_light"] = "E24", rec["light"] = light_json(obj, it->second, out.vertex_normals[id]);
      if (plan.attributes.uv >= 0 && !obj.uv.empty()) rec["uv"] = {obj.uv[v].x, obj.uv[v].y};
      log.add(rec);
    }
  }
  if (plan.lighting) {
    ojson normals = ojson::array();
    for (size_t p = 0; p < out.topology.polygons(); ++p)
      if (log.polygon(uint32_t(p)))
        normals.push_back({{"polygon", p},
                           {"eq", "E7"},
                           {"normal", arr(out.face_normals[p])},
                           {"centroid", arr(out.centroids[p])}});
    log.set("face_normals", normals);
  }
}

}  // namespace pt
