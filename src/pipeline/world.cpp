// Step 1 of the lecture: polygons leave the database and are placed in world space.
#include <cmath>

#include "pipeline/stages.h"
#include "pipeline/transforms.h"

namespace pt {
namespace {

const char* step_eq(const std::string& kind) {
  if (kind == "translate") return "E2";
  if (kind == "scale") return "E3";
  if (kind == "matrix") return "E5";
  return "E4";
}

Topology build_topology(const Scene& scene) {
  Topology t;
  uint32_t base = 0;
  t.offsets.push_back(0);
  for (uint32_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    t.first_vertex.push_back(base);
    for (uint32_t f = 0; f < obj.face_count(); ++f) {
      for (uint32_t k = obj.face_offsets[f]; k < obj.face_offsets[f + 1]; ++k) t.corners.push_back(base + obj.corners[k]);
      t.offsets.push_back(uint32_t(t.corners.size()));
      t.object.push_back(o);
      t.face.push_back(f);
    }
    base += uint32_t(obj.vertices.size());
  }
  t.vertices = base;
  return t;
}

ojson object_json(const Object& obj, size_t index, const dmat4& world, bool normals) {
  ojson steps = ojson::array();
  for (const TransformStep& s : obj.transform)
    steps.push_back({{"eq", step_eq(s.kind)}, {"step", s.kind}, {"value", s.value}, {"matrix", rows(s.matrix)}});
  ojson rec = {{"object", index}, {"name", obj.name}, {"path", obj.path}, {"parent", obj.parent},
               {"transform", steps}, {"eq", "E5"}, {"M_local", rows(obj.local)}, {"M_world", rows(world)},
               {"det", glm::determinant(dmat3(world))}};
  if (normals) rec["normal_matrix"] = {{"eq", "E7"}, {"via", "E8"}, {"matrix", rows(normal_matrix(world))}};
  return rec;
}

}  // namespace

std::vector<bool> traced_vertices(const Topology& t, const StageLog& log) {
  std::vector<bool> wanted(t.vertices, !log.filter().polygons);
  if (log.filter().polygons)
    for (uint32_t id : *log.filter().polygons)
      if (id < t.polygons())
        for (uint32_t k = t.offsets[id]; k < t.offsets[id + 1]; ++k) wanted[t.corners[k]] = true;
  return wanted;
}

WorldOut world_stage(const Scene& scene, const Plan& plan, StageLog* log) {
  WorldOut out;
  out.topology = build_topology(scene);
  out.matrices = world_matrices(scene);  // E5
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const dmat4& m = out.matrices[o];
    out.orientation.push_back(glm::determinant(dmat3(m)) < 0 ? -1.0 : 1.0);
    for (const dvec3& v : scene.objects[o].vertices) out.positions.push_back(dvec3(m * dvec4(v, 1.0)));  // E1
  }
  if (plan.lighting) {
    // E7: the model-space face normal carried by (M3^-1)^T stays perpendicular to the face.
    const Topology& t = out.topology;
    std::vector<dmat3> nm;
    for (const dmat4& m : out.matrices) nm.push_back(normal_matrix(m));
    std::vector<dvec3> corners;
    for (size_t p = 0; p < t.polygons(); ++p) {
      const Object& obj = scene.objects[t.object[p]];
      corners.clear();
      dvec3 centroid(0.0);
      for (uint32_t k = t.offsets[p]; k < t.offsets[p + 1]; ++k) {
        corners.push_back(obj.vertices[t.corners[k] - t.first_vertex[t.object[p]]]);
        centroid += out.positions[t.corners[k]];
      }
      dvec3 n = nm[t.object[p]] * newell_normal(corners) * (obj.front_ccw ? -1.0 : 1.0);
      double len = glm::length(n);
      out.face_normals.push_back(len > 0 ? n / len : dvec3(0.0));
      out.centroids.push_back(centroid / double(corners.size()));
    }
  }
  if (log) {
    log->set("eq", plan.lighting ? ojson::array({"E1", "E2", "E3", "E4", "E5", "E7", "E8"})
                                 : ojson::array({"E1", "E2", "E3", "E4", "E5"}));
    ojson objects = ojson::array();
    for (size_t o = 0; o < scene.objects.size(); ++o) objects.push_back(object_json(scene.objects[o], o, out.matrices[o], plan.lighting));
    log->set("objects", objects);
    const std::vector<bool> wanted = traced_vertices(out.topology, *log);
    for (size_t o = 0; o < scene.objects.size(); ++o)
      for (size_t v = 0; v < scene.objects[o].vertices.size(); ++v) {
        const size_t id = out.topology.first_vertex[o] + v;
        if (wanted[id])
          log->add({{"vertex", id}, {"object", o}, {"index", v}, {"eq", "E1"}, {"model", arr(scene.objects[o].vertices[v])},
                    {"world", arr(out.positions[id])}});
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
