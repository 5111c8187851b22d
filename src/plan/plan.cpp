#include "plan/plan.h"

#include <algorithm>
#include <vector>

#include "base/boundaries.h"
#include "base/newell.h"
#include "scene/transforms.h"

namespace pt {
namespace {

constexpr size_t kConvexityBudget = 4'000'000;  // vertex-plane tests; beyond it, keep the z-buffer

std::string plane_list(const std::vector<int>& planes) {
  std::string s;
  for (int p : planes) s += std::string(s.empty() ? "" : ", ") + kPlaneNames[p];
  return s;
}

ObjectClip classify(const Object& obj, const dmat4& to_clip, std::string& why) {
  dvec3 lo(1e300), hi(-1e300);
  for (const dvec3& v : obj.vertices) lo = glm::min(lo, v), hi = glm::max(hi, v);
  bool inside_all = true;
  std::vector<int> out_all;
  int outside_count[6] = {};
  for (int c = 0; c < 8; ++c) {
    dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    const dvec4 q = to_clip * dvec4(corner, 1.0);
    Boundaries b = boundaries(q);
    // The clip stage computes these values in another order and rounds differently: decide
    // for the whole object only with a margin, and leave the near-ties to the clipper.
    const double margin =
        1e-9 * std::max({std::abs(q.x), std::abs(q.y), std::abs(q.z), std::abs(q.w)});
    for (int p = 0; p < 6; ++p) {
      if (b.b[p] <= margin) inside_all = false;
      if (b.b[p] < -margin) ++outside_count[p];
    }
  }
  for (int p = 0; p < 6; ++p)
    if (outside_count[p] == 8) out_all.push_back(p);
  if (!out_all.empty()) {
    why = "trivial reject (E12): its bounding box lies outside the " + plane_list(out_all) +
          " plane" + (out_all.size() > 1 ? "s" : "");
    return ObjectClip::Reject;
  }
  if (inside_all) {
    why = "trivial accept (E12): its bounding box lies inside every plane";
    return ObjectClip::Accept;
  }
  std::vector<int> crossed;
  for (int p = 0; p < 6; ++p)
    if (outside_count[p] > 0) crossed.push_back(p);
  why = "its bounding box crosses the " + plane_list(crossed) + " plane" +
        (crossed.size() > 1 ? "s" : "") + ": each polygon is clipped (E12, E13)";
  return ObjectClip::Clip;
}

// "flat shading (E25) for 2 objects, phong (E22) for 1": the models the drawn objects use.
std::string shading_summary(const Scene& scene, const std::vector<size_t>& drawn) {
  const char* eq[] = {"", "E25", "E20, E21", "E22"};
  std::string s;
  for (Shading m : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    size_t n = std::count_if(drawn.begin(), drawn.end(),
                             [&](size_t i) { return scene.shading_of(scene.objects[i]) == m; });
    if (n)
      s += std::string(s.empty() ? "" : "; ") + to_string(m) + " shading (" + eq[int(m)] +
           ") for " + std::to_string(n) + " object(s)";
  }
  return s + ", with the Phong reflection model (E24)";
}

// Which values the vertices must carry: only those a drawn object uses.
void plan_attributes(const Scene& scene, const std::vector<size_t>& drawn, Plan& plan) {
  bool intensity = false, parts = false, phong = false, textured = false;
  for (size_t i : drawn) {
    const Object& o = scene.objects[i];
    const Shading m = scene.shading_of(o);
    const bool tex = o.material.texture != nullptr;
    intensity |= m == Shading::Gouraud && !tex;
    parts |= m == Shading::Gouraud && tex;
    phong |= m == Shading::Phong;
    textured |= tex;
  }
  Attributes& a = plan.attributes;
  auto why = [&](const std::string& w) { plan.attribute_why.push_back(w); };
  if (intensity) a.I = a.add(3), why("I: Gouraud interpolates the vertex intensities (E20, E21)");
  if (parts)
    a.A = a.add(3), a.S = a.add(3),
    why("A, S: textured Gouraud interpolates E24's parts; the texel colour multiplies A per pixel");
  if (phong)
    a.N = a.add(3), a.P = a.add(3),
    why("N, P: Phong interpolates normals and positions, then applies E24 per pixel (E22)");
  if (textured)
    a.uv = a.add(2), why("uv: a textured object needs its texture coordinates per pixel");
  plan.vertex_lighting = intensity || parts;
  plan.vertex_normals = plan.vertex_lighting || phong;
}

}  // namespace

bool closed_convex(const Object& obj, std::string& why) {
  const size_t faces = obj.face_count();
  // Closed: each directed edge a->b appears once and its twin b->a once. The edges as a->b in
  // one sorted array (a in the high half): 8 bytes an edge, where a map took about 64.
  std::vector<uint64_t> edges;
  edges.reserve(obj.corners.size());
  for (size_t f = 0; f < faces; ++f) {
    uint32_t s = obj.face_offsets[f], e = obj.face_offsets[f + 1];
    for (uint32_t k = s; k < e; ++k)
      edges.push_back(uint64_t(obj.corners[k]) << 32 | obj.corners[k + 1 < e ? k + 1 : s]);
  }
  std::sort(edges.begin(), edges.end());
  auto count = [&](uint64_t edge) {
    const auto [lo, hi] = std::equal_range(edges.begin(), edges.end(), edge);
    return hi - lo;
  };
  for (size_t i = 0; i < edges.size();) {  // each distinct edge once, in order
    const uint64_t edge = edges[i];
    const auto n = count(edge);
    if (n != 1 || count(edge << 32 | edge >> 32) != 1) {
      why = "it is not closed: edge " + std::to_string(edge >> 32) + "-" +
            std::to_string(uint32_t(edge)) + " does not have exactly one opposite neighbour";
      return false;
    }
    i += size_t(n);
  }
  if (faces * obj.vertices.size() > kConvexityBudget) {
    why = "it has too many polygons to prove it convex cheaply";
    return false;
  }
  for (size_t f = 0; f < faces; ++f) {
    std::vector<dvec3> p;
    for (uint32_t k = obj.face_offsets[f]; k < obj.face_offsets[f + 1]; ++k)
      p.push_back(obj.vertices[obj.corners[k]]);
    const dvec3 n = front_normal(p, obj.front_ccw);  // E9: outward
    double size = 0;
    for (const dvec3& v : p) size = std::max(size, glm::length(v - p[0]));
    for (const dvec3& v : obj.vertices) {
      if (glm::dot(v - p[0], n) > 1e-9 * glm::length(n) * size) {
        why = "it is not convex: a vertex lies outside the plane of face " + std::to_string(f);
        return false;
      }
    }
  }
  return true;
}

Plan make_plan(const Scene& scene, const PlanOptions& options) {
  Plan plan;
  plan.full = options.full;
  // A stage whose `full` is false leaves out `left_out`.
  auto set = [&](Stage s, bool full, std::string why, std::string left_out = "") {
    plan.why[int(s)] = std::move(why);
    if (!full) plan.left_out[int(s)] = std::move(left_out);
  };
  set(Stage::World, true, "every vertex is placed in the world (E5)");
  set(Stage::Eye, true, "every vertex is seen from the camera (E6)");

  bool any_cull = std::any_of(scene.objects.begin(), scene.objects.end(),
                              [](const Object& o) { return o.cull && o.face_count(); });
  set(Stage::Cull, any_cull,
      any_cull ? "back faces are removed (E9)" : "culling is off for every object",
      "the back-face test (E9)");

  const dmat4 to_eye = view_matrix(scene.camera).matrix;
  const dmat4 to_clip = perspective(scene.camera, double(scene.width) / scene.height) * to_eye;
  const std::vector<dmat4> world = world_matrices(scene);
  size_t to_clip_count = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    std::string why;
    ObjectClip c = ObjectClip::Clip;
    if (scene.objects[i].face_count() == 0) {
      why = "it has no polygons of its own";
      c = ObjectClip::Reject;
    } else if (options.full) {
      why = "full plan: every polygon goes through the clipper";
    } else {
      c = classify(scene.objects[i], to_clip * world[i], why);
    }
    to_clip_count += c == ObjectClip::Clip;
    plan.object_clip.push_back(c);
    plan.object_why.push_back(why);
  }
  set(Stage::Clip, to_clip_count > 0,
      to_clip_count > 0
          ? std::to_string(to_clip_count) +
                " object(s) cross the clip volume: their polygons are clipped (E11-E13)"
          : "projection (E10) only: every object was trivially accepted or rejected (E12)",
      "Sutherland-Hodgman clipping (E13)");
  set(Stage::Screen, true, "perspective division and viewport (E14, E15)");
  set(Stage::Raster, true, "scanline spans (E16, E17)");

  // E12's corollary in seed 000: for a single closed convex object, the faces left after
  // culling never overlap on screen, so no depth test is needed.
  std::vector<size_t> drawn;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (plan.object_clip[i] != ObjectClip::Reject) drawn.push_back(i);
  std::string why;
  bool convex_alone = !options.full && drawn.size() == 1 && scene.objects[drawn[0]].cull &&
                      closed_convex(scene.objects[drawn[0]], why);
  if (options.full)
    why = "full plan: every fragment is depth-tested";
  else if (drawn.size() != 1)
    why = std::to_string(drawn.size()) + " objects are drawn: they may hide each other";
  else if (!scene.objects[drawn[0]].cull)
    why = "culling is off, so back faces may hide front faces";
  else if (!convex_alone)
    why = "the one object drawn may hide itself: " + why;
  plan.depth_test = !convex_alone;
  set(Stage::Depth, plan.depth_test,
      convex_alone
          ? "one closed convex object with culling: culling alone solves visibility (seed 000); pixels are written in draw order"
          : "z-buffer (E18, E19): " + why,
      "the depth test (E19)");

  plan.lighting = scene.lit();
  set(Stage::Shade, true,
      plan.lighting ? shading_summary(scene, drawn)
      : scene.lights.empty()
          ? "no lights: each material colour is shown as it is; no normals are computed"
          : "shading is \"none\": each material colour is shown as it is; no normals are computed");
  plan_attributes(scene, drawn, plan);
  return plan;
}

namespace {
std::string joined(const std::vector<std::string>& parts) {
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}
}  // namespace

ojson Plan::to_json() const {
  ojson stages = ojson::array();
  for (int i = 0; i < kStageCount; ++i) {
    ojson s = {{"stage", stage_name(Stage(i))},
               {"work", reduced(Stage(i)) ? "reduced" : "full"},
               {"why", why[i]}};
    if (reduced(Stage(i))) s["left_out"] = left_out[i];
    stages.push_back(std::move(s));
  }
  ojson effects = ojson::array();
  effects.push_back(
      {{"effect", "depth_test"}, {"on", depth_test}, {"why", why[int(Stage::Depth)]}});
  effects.push_back({{"effect", "lighting"}, {"on", lighting}, {"why", why[int(Stage::Shade)]}});
  effects.push_back(
      {{"effect", "normals"},
       {"on", lighting},
       {"why", lighting ? "lighting needs face normals (E7, E9, E25)" : "nothing is lit"}});
  effects.push_back(
      {{"effect", "vertex_normals"},
       {"on", vertex_normals},
       {"why", vertex_normals
                   ? "a Gouraud or Phong object is lit: normals at the vertices (E23, E7)"
                   : "no lit Gouraud or Phong object: face normals are enough"}});
  effects.push_back({{"effect", "vertex_lighting"},
                     {"on", vertex_lighting},
                     {"why", vertex_lighting ? "a Gouraud object is lit: E24 at each vertex (E20)"
                                             : "no lit Gouraud object"}});
  effects.push_back(
      {{"effect", "interpolated_attributes"},
       {"on", attributes.count > 0},
       {"why", attribute_why.empty()
                   ? std::string("flat or unlit, untextured: a polygon's colour is one value")
                   : joined(attribute_why)},
       {"slots", attributes.to_json()}});
  ojson objects = ojson::array();
  const char* names[] = {"accept", "reject", "clip"};
  for (size_t i = 0; i < object_clip.size(); ++i)
    objects.push_back(
        {{"object", i}, {"clip", names[int(object_clip[i])]}, {"why", object_why[i]}});
  return {{"full", full}, {"stages", stages}, {"effects", effects}, {"objects", objects}};
}

}  // namespace pt
