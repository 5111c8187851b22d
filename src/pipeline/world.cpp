// Step 1 of the lecture: polygons leave the database and are placed in world space.
// A traced run fills a WorldWitness; records/world.cpp turns it and the output into the records.
#include <cmath>
#include <map>
#include <stdexcept>

#include "base/newell.h"
#include "base/parallel.h"
#include "pipeline/reflection.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// Vertices and polygons per thread below which one thread does it all (base/parallel.h).
constexpr size_t kGrain = 4096;

// The objects' faces one after another. An object's faces are consecutive runs of its corner
// list, so its corners are copied in one go, shifted to the shared vertex numbering.
void build_topology(const Scene& scene, Topology& t) {
  t.clear();
  // One object, numbered from its first vertex: its own corner list and face offsets are the
  // topology's, so they are viewed, not copied (12 + 4 MB at a million triangles).
  if (scene.objects.size() == 1 && scene.objects[0].face_count() &&
      scene.objects[0].face_offsets[0] == 0) {
    const Object& obj = scene.objects[0];
    const uint32_t faces = uint32_t(obj.face_count());
    t.corner_vertex.view({obj.corners.data(), obj.face_offsets[faces]});
    t.offsets.view(obj.face_offsets);
    t.object.assign(faces, 0);
    t.first_polygon = {0}, t.first_vertex = {0};
    t.vertices = obj.vertices.size();
    return;
  }
  uint32_t base = 0;
  t.offsets.push_back(0);
  for (uint32_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    t.first_vertex.push_back(base);
    t.first_polygon.push_back(uint32_t(t.object.size()));
    const uint32_t faces = uint32_t(obj.face_count());
    if (faces) {
      const uint32_t first = obj.face_offsets[0], start = uint32_t(t.corner_vertex.size());
      for (uint32_t k = first; k < obj.face_offsets[faces]; ++k)
        t.corner_vertex.push_back(base + obj.corners[k]);
      for (uint32_t f = 0; f < faces; ++f)
        t.offsets.push_back(start + obj.face_offsets[f + 1] - first);
      t.object.insert(t.object.end(), faces, o);
    }
    base += uint32_t(obj.vertices.size());
  }
  t.vertices = base;
}

// E1 for every vertex of every object.
void world_positions(const Scene& scene, WorldOut& out) {
  out.positions.resize(out.topology.vertices);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const dmat4& m = out.matrices[o];
    const std::vector<dvec3>& model = scene.objects[o].vertices;
    dvec3* world = out.positions.data() + out.topology.first_vertex[o];
    parallel_for(model.size(), kGrain, false, [&](size_t b, size_t e) {
      for (size_t v = b; v < e; ++v) world[v] = dvec3(m * dvec4(model[v], 1.0));
    });
  }
}

// E7: a mesh's own normal, carried to the world by the normal matrix.
dvec3 mesh_normal(const dmat3& nm, const dvec3& model) {
  return unit_or_zero(nm * unit_or_zero(model));
}

// E23: a vertex's normal is the normalised sum of the unit normals of the polygons around it;
// a mesh's own normals are carried to the world by the normal matrix instead (E7).
// With `around`, each vertex's list of the polygons summed for it.
void vertex_normals(const Scene& scene, const std::vector<dmat3>& nm, WorldOut& out,
                    std::vector<std::vector<uint32_t>>* around) {
  // The sums run polygon by polygon in draw order on one thread (a sum's rounding depends on
  // its order); normalising is per vertex, so it may be split.
  const Topology& t = out.topology;
  out.vertex_normals.assign(t.vertices, dvec3(0.0));
  if (around) around->assign(t.vertices, {});
  // No face normals: an untraced run that made none because no drawn, lit object needs E23
  // (face_normals_needed); the objects without normals of their own are then never lit.
  const size_t summed = out.face_normals.empty() ? 0 : t.polygons();
  for (size_t p = 0; p < summed; ++p) {
    const Object& obj = scene.objects[t.object[p]];
    // it brings its own normals: skip its faces (consecutive, build_topology)
    if (!obj.normals.empty()) {
      p += obj.face_count() - 1;
      continue;
    }
    for (uint32_t v : t.corners(p)) {
      out.vertex_normals[v] += out.face_normals[p];
      if (around) (*around)[v].push_back(uint32_t(p));
    }
  }
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    parallel_for(obj.vertices.size(), kGrain, false, [&](size_t b, size_t e) {
      for (size_t v = b; v < e; ++v) {
        dvec3& n = out.vertex_normals[t.first_vertex[o] + v];
        // zero for a vertex of zero-area polygons only: never lit by it
        n = obj.normals.empty() ? unit_or_zero(n) : mesh_normal(nm[o], obj.normals[v]);
      }
    });
  }
}

// The values each vertex carries to the clipper (the plan's Attributes): E24 at the vertex for
// Gouraud, the normal and position for Phong, texture coordinates for a texture.
// With `light`, E24's terms at each Gouraud vertex that `wanted` names.
void vertex_attributes(const Scene& scene, const Plan& plan, const std::vector<dmat3>& nm,
                       WorldOut& out, std::map<uint32_t, ReflectionTerms>* light,
                       const std::vector<bool>& wanted) {
  const Attributes& a = plan.attributes;
  const Topology& t = out.topology;
  out.attributes.assign(t.vertices * a.count, 0.0);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    // The plan made slots for the objects it draws; a rejected object needs none.
    if (plan.object_clip[o] == ObjectClip::Reject) continue;
    const Object& obj = scene.objects[o];
    const Shading model = scene.shading_of(obj);
    const bool textured = obj.material.texture != nullptr;
    // The vertex normals kept, or (none kept) the mesh's own, made here (vertex_normals_kept).
    auto normal = [&](size_t id, size_t v) {
      return out.vertex_normals.empty() ? mesh_normal(nm[o], obj.normals[v])
                                        : out.vertex_normals[id];
    };
    auto vertex = [&](size_t v) {
      const size_t id = t.first_vertex[o] + v;
      double* at = &out.attributes[id * a.count];
      auto put = [&](int slot, const auto& value) {
        if (slot < 0)
          throw std::logic_error(
              "world stage: an attribute the plan gave no slot; this is a bug in pipetrace");
        for (int c = 0; c < value.length(); ++c) at[slot + c] = value[c];
      };
      if (model == Shading::Gouraud) {
        ReflectionTerms* terms = light && wanted[id] ? &(*light)[uint32_t(id)] : nullptr;
        const Reflection r =
            reflect(scene, obj.material, out.positions[id], normal(id, v), scene.camera.eye, terms);
        if (textured)
          put(a.A, r.A), put(a.S, r.S);
        else
          put(a.I, r.I(obj.material.colour));
      }
      if (model == Shading::Phong) put(a.N, normal(id, v)), put(a.P, out.positions[id]);
      if (textured) put(a.uv, obj.uv[v]);
    };
    parallel_for(obj.vertices.size(), kGrain, light != nullptr, [&](size_t b, size_t e) {
      for (size_t v = b; v < e; ++v) vertex(v);
    });
  }
}

// E7: the model-space face normal carried by (M3^-1)^T stays perpendicular to the face.
void face_normals(const Scene& scene, const std::vector<dmat3>& nm, WorldOut& out) {
  const Topology& t = out.topology;
  out.face_normals.resize(t.polygons());
  out.centroids.resize(t.polygons());
  parallel_for(t.polygons(), kGrain, false, [&](size_t b, size_t e) {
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
    if (plan.object_clip[o] == ObjectClip::Reject || scene.shading_of(obj) == Shading::None)
      continue;
    if (scene.shading_of(obj) == Shading::Flat || obj.normals.empty()) return true;
  }
  return false;
}

// The vertex normals are kept in WorldOut where E23 must sum them (a drawn, lit Gouraud or Phong
// object without normals of its own) or a traced run shows them. Otherwise every such object
// brings its own, and each is made where E24 or the Phong slot needs it (E7): at a million
// triangles that is 12 MB not kept.
bool vertex_normals_kept(const Scene& scene, const Plan& plan, bool traced) {
  if (traced) return true;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    const Shading model = scene.shading_of(obj);
    const bool smooth = model == Shading::Gouraud || model == Shading::Phong;
    if (plan.object_clip[o] != ObjectClip::Reject && smooth && obj.normals.empty()) return true;
  }
  return false;
}

}  // namespace

std::vector<bool> traced_vertices(const Topology& t, const TraceFilter& filter) {
  std::vector<bool> wanted(t.vertices, !filter.polygons);
  if (filter.polygons)
    for (uint32_t id : *filter.polygons)
      if (id < t.polygons())
        for (uint32_t v : t.corners(id)) wanted[v] = true;
  return wanted;
}

WorldOut world_stage(const Scene& scene, const Plan& plan, WorldWitness* witness, WorldOut out) {
  // tracing compiled out: the traced branches below go too
  if constexpr (!kTracing) witness = nullptr;
  out.clear();
  build_topology(scene, out.topology);
  out.matrices = world_matrices(scene);  // E5
  for (const dmat4& m : out.matrices)
    out.orientation.push_back(glm::determinant(dmat3(m)) < 0 ? -1.0 : 1.0);
  world_positions(scene, out);  // E1
  std::vector<dmat3> nm;
  for (const dmat4& m : out.matrices) nm.push_back(normal_matrix(m));
  // Traced, the face normals are made for the trace to show even where no drawn object needs them.
  if (plan.lighting && (witness || face_normals_needed(scene, plan))) face_normals(scene, nm, out);
  if (plan.vertex_normals && vertex_normals_kept(scene, plan, witness))
    vertex_normals(scene, nm, out, witness ? &witness->around : nullptr);
  const std::vector<bool> wanted =
      witness ? traced_vertices(out.topology, witness->filter) : std::vector<bool>();
  if (plan.attributes.count)
    vertex_attributes(scene, plan, nm, out, witness ? &witness->light : nullptr, wanted);
  return out;
}

}  // namespace pt
