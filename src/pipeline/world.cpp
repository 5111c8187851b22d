// Step 1 of the lecture: polygons leave the database and are placed in world space.
#include <cmath>
#include <stdexcept>

#include "base/newell.h"
#include "base/parallel.h"
#include "pipeline/reflection.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"
#include "scene/surfaces.h"

namespace pt {
namespace {

const char* step_eq(const std::string& kind) {
  if (kind == "translate") return "E2";
  if (kind == "scale") return "E3";
  if (kind == "matrix") return "E5";
  return "E4";
}

// Vertices and polygons per thread below which one thread does it all (base/parallel.h).
constexpr size_t kGrain = 4096;

// The objects' faces one after another. An object's faces are consecutive runs of its corner
// list, so its corners are copied in one go, shifted to the shared vertex numbering.
void build_topology(const Scene& scene, Topology& t) {
  t.clear();
  uint32_t base = 0;
  t.offsets.push_back(0);
  for (uint32_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    t.first_vertex.push_back(base);
    const uint32_t faces = uint32_t(obj.face_count());
    if (faces) {
      const uint32_t first = obj.face_offsets[0], start = uint32_t(t.corner_vertex.size());
      for (uint32_t k = first; k < obj.face_offsets[faces]; ++k) t.corner_vertex.push_back(base + obj.corners[k]);
      for (uint32_t f = 0; f < faces; ++f) t.offsets.push_back(start + obj.face_offsets[f + 1] - first);
      t.object.insert(t.object.end(), faces, o);
      for (uint32_t f = 0; f < faces; ++f) t.face.push_back(f);
    }
    base += uint32_t(obj.vertices.size());
  }
  t.vertices = base;
}

// E1 for every vertex of every object.
void world_positions(const Scene& scene, WorldOut& out, bool serial) {
  out.positions.resize(out.topology.vertices);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const dmat4& m = out.matrices[o];
    const std::vector<dvec3>& model = scene.objects[o].vertices;
    dvec3* world = out.positions.data() + out.topology.first_vertex[o];
    parallel_for(model.size(), kGrain, serial, [&](size_t b, size_t e) {
      for (size_t v = b; v < e; ++v) world[v] = dvec3(m * dvec4(model[v], 1.0));
    });
  }
}

ojson object_json(const Object& obj, size_t index, const dmat4& world, bool normals) {
  ojson steps = ojson::array();
  for (const TransformStep& s : obj.transform)
    steps.push_back({{"eq", step_eq(s.kind)}, {"step", s.kind}, {"value", s.value}, {"matrix", rows(s.matrix)}});
  ojson rec = {{"object", index}, {"name", obj.name}, {"path", obj.path}, {"parent", obj.parent},
               {"transform", steps}, {"eq", "E5"}, {"M_local", rows(obj.local)}, {"M_world", rows(world)},
               {"det", glm::determinant(dmat3(world))}};
  if (obj.state) {  // E5's time-varying transformation, at this frame
    const AnimationState& st = *obj.state;
    rec["animation"] = {{"frame", st.frame}, {"t", st.t}, {"M_anim", rows(st.matrix)}, {"is", "M_anim = T(t) R(t) S(t); M_local = M_anim * M_still"},
                        {"M_still", rows(obj.still)}, {"tracks", st.tracks}};
  }
  if (normals) {
    // E8's cross products against GLM's general inverse: a second method, in the trace.
    const dmat3 by_e8 = normal_matrix(world), by_glm = glm::transpose(glm::inverse(dmat3(world)));
    double diff = 0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) diff = std::max(diff, std::abs(by_e8[c][r] - by_glm[c][r]));
    rec["normal_matrix"] = {{"eq", "E7"}, {"via", "E8"}, {"matrix", rows(by_e8)}, {"glm_inverse_transpose", rows(by_glm)},
                            {"max_difference", diff}};
  }
  return rec;
}

// E23: a vertex's normal is the normalised sum of the unit normals of the polygons around it;
// a mesh's own normals are carried to the world by the normal matrix instead (E7).
void vertex_normals(const Scene& scene, const std::vector<dmat3>& nm, WorldOut& out, std::vector<ojson>* from) {
  // The sums run polygon by polygon in draw order on one thread (a sum's rounding depends on
  // its order); normalising is per vertex, so it may be split.
  const Topology& t = out.topology;
  out.vertex_normals.assign(t.vertices, dvec3(0.0));
  std::vector<std::vector<uint32_t>> around(from ? t.vertices : 0);
  // No face normals: an untraced run that made none because no drawn, lit object needs E23
  // (face_normals_needed); the objects without normals of their own are then never lit.
  const size_t summed = out.face_normals.empty() ? 0 : t.polygons();
  for (size_t p = 0; p < summed; ++p) {
    const Object& obj = scene.objects[t.object[p]];
    if (!obj.normals.empty()) {  // it brings its own normals: skip its faces (consecutive, build_topology)
      p += obj.face_count() - 1;
      continue;
    }
    for (uint32_t v : t.corners(p)) {
      out.vertex_normals[v] += out.face_normals[p];
      if (from) around[v].push_back(uint32_t(p));
    }
  }
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    parallel_for(obj.vertices.size(), kGrain, from != nullptr, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      dvec3& n = out.vertex_normals[t.first_vertex[o] + v];
      if (!obj.normals.empty()) n = nm[o] * unit_or_zero(obj.normals[v]);
      n = unit_or_zero(n);  // zero for a vertex of zero-area polygons only: never lit by it
      if (from)
        (*from)[t.first_vertex[o] + v] = obj.normals.empty()
            ? ojson{{"eq", "E23"}, {"polygons", around[t.first_vertex[o] + v]}}
            : ojson{{"eq", "E7"}, {"from", obj.surface ? "the surface's exact normal (" + std::string(obj.surface->kind == Surface::Sphere ? "position / radius" : "cross(dS/du, dS/dv)") + "), by the normal matrix"
                                                    : std::string("the scene's normal, by the normal matrix")}, {"model", arr(obj.normals[v])}};
    }
    });
  }
}

// The values each vertex carries to the clipper (the plan's Attributes): E24 at the vertex for
// Gouraud, the normal and position for Phong, texture coordinates for a texture.
void vertex_attributes(const Scene& scene, const Plan& plan, WorldOut& out, std::vector<ojson>* light) {
  const Attributes& a = plan.attributes;
  const Topology& t = out.topology;
  out.attributes.assign(t.vertices * a.count, 0.0);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    // The plan made slots for the objects it draws; a rejected object needs none.
    if (plan.object_clip[o] == ObjectClip::Reject) continue;
    const Object& obj = scene.objects[o];
    const Shading model = scene.shading_of(obj);
    const bool textured = obj.material.texture != nullptr;
    auto vertex = [&](size_t v, ojson& terms) {
      const size_t id = t.first_vertex[o] + v;
      double* at = &out.attributes[id * a.count];
      auto put = [&](int slot, const auto& value) {
        if (slot < 0) throw std::logic_error("world stage: an attribute the plan gave no slot; this is a bug in pipetrace");
        for (int c = 0; c < value.length(); ++c) at[slot + c] = value[c];
      };
      if (model == Shading::Gouraud) {
        const Reflection r = reflect(scene, obj.material, out.positions[id], out.vertex_normals[id], scene.camera.eye,
                                     light ? &terms : nullptr);
        if (textured) put(a.A, r.A), put(a.S, r.S);
        else put(a.I, r.I(obj.material.colour));
        if (light) {
          terms["N_from"] = glm::length(out.vertex_normals[id]) == 0 ? "none: no polygon with an area uses this vertex, so N = 0"
                            : obj.normals.empty()                    ? "the vertex normal (E23)"
                                                                     : "the scene's vertex normal (E7)";
          terms["C"] = textured ? ojson("the texel colour, per pixel") : arr(obj.material.colour);
          if (!textured) terms["I"] = arr(r.I(obj.material.colour));
          (*light)[id] = terms;
        }
      }
      if (model == Shading::Phong) put(a.N, out.vertex_normals[id]), put(a.P, out.positions[id]);
      if (textured) put(a.uv, obj.uv[v]);
    };
    parallel_for(obj.vertices.size(), kGrain, light != nullptr, [&](size_t b, size_t e) {
      ojson terms;  // E24's terms when traced (reflect() overwrites them), made once, not per vertex
      for (size_t v = b; v < e; ++v) vertex(v, terms);
    });
  }
}

// E7: the model-space face normal carried by (M3^-1)^T stays perpendicular to the face.
void face_normals(const Scene& scene, const std::vector<dmat3>& nm, WorldOut& out, bool serial) {
  const Topology& t = out.topology;
  out.face_normals.resize(t.polygons());
  out.centroids.resize(t.polygons());
  parallel_for(t.polygons(), kGrain, serial, [&](size_t b, size_t e) {
    std::vector<dvec3> corners;  // one per thread, reused polygon after polygon
    for (size_t p = b; p < e; ++p) {
      const Object& obj = scene.objects[t.object[p]];
      corners.clear();
      dvec3 centroid(0.0);
      for (uint32_t v : t.corners(p)) {
        corners.push_back(obj.vertices[v - t.first_vertex[t.object[p]]]);
        centroid += out.positions[v];
      }
      const dvec3 n = nm[t.object[p]] * unit_or_zero(front_normal(corners, obj.front_ccw));
      out.face_normals[p] = unit_or_zero(n);
      out.centroids[p] = centroid / double(corners.size());
    }
  });
}

// Face normals serve flat shading (E25) and E23's sums; a Gouraud or Phong object that brings
// its own vertex normals needs none. An untraced run makes them only if a drawn object does.
bool face_normals_needed(const Scene& scene, const Plan& plan) {
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (plan.object_clip[o] == ObjectClip::Reject || scene.shading_of(obj) == Shading::None) continue;
    if (scene.shading_of(obj) == Shading::Flat || obj.normals.empty()) return true;
  }
  return false;
}

}  // namespace

std::vector<bool> traced_vertices(const Topology& t, const StageLog& log) {
  std::vector<bool> wanted(t.vertices, !log.filter().polygons);
  if (log.filter().polygons)
    for (uint32_t id : *log.filter().polygons)
      if (id < t.polygons())
        for (uint32_t v : t.corners(id)) wanted[v] = true;
  return wanted;
}

WorldOut world_stage(const Scene& scene, const Plan& plan, StageLog* log, WorldOut out) {
  if constexpr (!kTracing) log = nullptr;  // tracing compiled out: the traced branches below go too
  out.clear();
  build_topology(scene, out.topology);
  out.matrices = world_matrices(scene);  // E5
  for (const dmat4& m : out.matrices) out.orientation.push_back(glm::determinant(dmat3(m)) < 0 ? -1.0 : 1.0);
  world_positions(scene, out, log != nullptr);  // E1
  std::vector<dmat3> nm;
  for (const dmat4& m : out.matrices) nm.push_back(normal_matrix(m));
  if (plan.lighting && (log || face_normals_needed(scene, plan))) face_normals(scene, nm, out, log != nullptr);
  std::vector<ojson> normal_from, light;
  if (log) normal_from.resize(plan.vertex_normals ? out.topology.vertices : 0), light.resize(out.topology.vertices);
  if (plan.vertex_normals) vertex_normals(scene, nm, out, log ? &normal_from : nullptr);
  if (plan.attributes.count) vertex_attributes(scene, plan, out, log ? &light : nullptr);
  if (log) {
    ojson eqs = {"E1", "E2", "E3", "E4", "E5"};
    if (plan.lighting) eqs.push_back("E7"), eqs.push_back("E8");
    if (plan.vertex_normals) eqs.push_back("E23");
    if (plan.vertex_lighting) eqs.push_back("E24");
    log->set("eq", eqs);
    ojson objects = ojson::array();
    for (size_t o = 0; o < scene.objects.size(); ++o) objects.push_back(object_json(scene.objects[o], o, out.matrices[o], plan.lighting));
    log->set("objects", objects);
    if (ojson surfaces = surfaces_json(scene); !surfaces.empty()) log->set("surfaces", surfaces);  // where the normals come from
    const std::vector<bool> wanted = traced_vertices(out.topology, *log);
    for (size_t o = 0; o < scene.objects.size(); ++o)
      for (size_t v = 0; v < scene.objects[o].vertices.size(); ++v) {
        const size_t id = out.topology.first_vertex[o] + v;
        if (!wanted[id]) continue;
        ojson rec = {{"vertex", id}, {"object", o}, {"index", v}, {"eq", "E1"}, {"model", arr(scene.objects[o].vertices[v])},
                     {"world", arr(out.positions[id])}};
        if (!normal_from.empty() && glm::length(out.vertex_normals[id]) > 0)
          rec["normal"] = arr(out.vertex_normals[id]), rec["normal_from"] = normal_from[id];
        if (!light[id].is_null()) rec["eq_light"] = "E24", rec["light"] = light[id];
        if (plan.attributes.uv >= 0 && !scene.objects[o].uv.empty())
          rec["uv"] = {scene.objects[o].uv[v].x, scene.objects[o].uv[v].y};
        log->add(rec);
      }
    if (plan.lighting) {
      ojson normals = ojson::array();
      for (size_t p = 0; p < out.topology.polygons(); ++p)
        if (log->polygon(uint32_t(p)))
          normals.push_back({{"polygon", p}, {"eq", "E7"}, {"normal", arr(out.face_normals[p])}, {"centroid", arr(out.centroids[p])}});
      log->set("face_normals", normals);
    }
  }
  return out;
}

}  // namespace pt
