// Assignment: clipping in homogeneous coordinates (E10-E13). Replace the TODO in clip_plane;
// keep the functions' signatures and what they put in the witness (pipeline/witness.h): the
// trace's records are written from it, and the grader compares them with the reference's,
// field by field. Build it in your kit,
// where this file is clip.cpp at the top: cmake -S . -B build && cmake --build build && ./grade.sh
// run See lessons/assignments/clip/README.md for what is graded.
//
// As it is, this starter projects (E10), computes the boundary values (E11) and trivially accepts
// and rejects (E12), but drops every polygon that crosses a plane: such polygons vanish from the
// picture, and nothing behind the eye ever reaches the division (w <= 0 never gets there).
#include <algorithm>
#include <array>

#include "base/boundaries.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// A corner being clipped: its position and the attributes that go with it (E13).
struct Corner {
  dvec4 p;
  std::array<double, kMaxAttributes> a;
};

// The new vertex lies on the plane; rounding in P0 + t (P1 - P0) can leave it a hair outside
// (w - z = -7e-15, so zs = 1.0000000000000002). Put it exactly on.
[[maybe_unused]] void onto_plane(int plane, dvec4& p) {
  switch (plane) {
    case 0: p.x = -p.w; break;  // left: w + x = 0
    case 1: p.x = p.w; break;   // right: w - x = 0
    case 2: p.y = -p.w; break;  // bottom
    case 3: p.y = p.w; break;   // top
    case 4: p.z = 0; break;     // near: z = 0
    case 5: p.z = p.w; break;   // far: w - z = 0
  }
}

// TODO (E13): Sutherland-Hodgman against one plane. Walk the edges of `in` (corner i to corner
// i + 1, and the last one back to the first), with b0, b1 the plane's boundary values at the two
// ends (boundaries(p).b[plane], E11):
//   - keep the first end when b0 >= 0 (a corner exactly on the plane is kept once, never doubled);
//   - when the edge strictly crosses (b0 > 0 > b1, or b0 < 0 < b1), add the new corner
//     P = P0 + t (P1 - P0), t = b0 / (b0 - b1), with P0 the edge's INSIDE end (so two polygons
//     sharing the edge make the same corner), its attributes a = a0 + t (a1 - a0) with the same
//     t (layout.count of them), then onto_plane(plane, P);
//   - for each crossing, when `crossings` is given, push_back a ClipCrossing: the edge's inside
//     corner's index in `in` and its outside corner's, b at the inside end and at the outside
//     end, t, P, and the new corner's layout.count attributes.
// The starter drops every polygon that crosses a plane (it returns no corners).
void clip_plane(int plane, const Attributes& layout, const std::vector<Corner>& in,
                std::vector<Corner>& out, std::vector<ClipCrossing>* crossings) {
  out.clear();
  (void)plane, (void)layout, (void)in, (void)crossings;
}

}  // namespace

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
// `witness` is null unless the run is traced: then each polygon the trace shows gets an entry.
ClipOut clip_stage(const Scene& scene, const Plan& plan, const WorldOut& world, const EyeOut& eye,
                   const CullOut& cull, ClipWitness* witness, ClipOut /*reuse*/) {
  const dmat4 P = perspective(scene.camera, double(scene.width) / scene.height);  // E10
  if (witness) witness->P = P;
  const Topology& topo = world.topology;
  ClipOut out;
  out.layout = plan.attributes;
  const int stride = plan.attributes.count;
  const std::vector<double>& attributes = world.attributes;
  out.vertices.reserve(topo.corner_vertex.size());
  out.ids.reserve(cull.visible.size());
  out.offsets.reserve(cull.visible.size() + 1);
  std::vector<Corner> poly, next;
  auto emit = [&](uint32_t id) {
    for (const Corner& v : poly) {
      out.vertices.push_back({v.p});
      out.attributes.insert(out.attributes.end(), v.a.begin(), v.a.begin() + stride);
    }
    out.close(id);
  };
  for (uint32_t id : cull.visible) {
    const uint32_t object = topo.object[id];
    const ObjectClip decision = plan.object_clip[object];
    ClipPolygon* seen =
        witness && witness->filter.polygon(id) ? &witness->polygons.emplace_back(id) : nullptr;
    if (decision == ObjectClip::Reject) {  // the plan rejects the whole object
      if (seen) seen->verdict = ClipVerdict::Reject, seen->by_object = true;
      continue;
    }
    poly.clear();
    for (uint32_t v : topo.corners(id)) {
      poly.push_back({P * dvec4(eye.positions[v], 1.0), {}});
      std::copy_n(attributes.begin() + size_t(v) * stride, stride, poly.back().a.begin());
      if (seen) seen->clip.push_back(poly.back().p);
    }
    if (decision == ObjectClip::Accept) {  // the plan accepts the whole object
      if (seen) seen->by_object = true;
      emit(id);
      continue;
    }
    // E12 for this polygon: which planes have every vertex outside, and which have any.
    int all_out = 0, any_out = 0;
    for (int plane = 0; plane < 6; ++plane) {
      bool all = true, any = false;
      for (const Corner& v : poly) {
        bool outside = boundaries(v.p).b[plane] < 0;
        all &= outside, any |= outside;
      }
      all_out |= all << plane, any_out |= any << plane;
    }
    if (all_out) {
      if (seen) seen->verdict = ClipVerdict::Reject, seen->outside = all_out;
      continue;
    }
    if (any_out) {
      for (int plane = 0; plane < 6 && poly.size() >= 3; ++plane) {
        if (!(any_out >> plane & 1)) continue;  // no vertex was ever outside this plane
        ClipPlane* step = seen ? &seen->planes.emplace_back(plane) : nullptr;
        clip_plane(plane, plan.attributes, poly, next, step ? &step->crossings : nullptr);
        poly.swap(next);
        if (step)
          for (const Corner& v : poly) step->after.push_back(v.p);
      }
      if (seen) seen->verdict = poly.size() >= 3 ? ClipVerdict::Clipped : ClipVerdict::ClippedAway;
      if (poly.size() < 3) continue;
    }
    emit(id);  // E12's trivial accept, or what is left of the polygon
  }
  return out;
}

}  // namespace pt
