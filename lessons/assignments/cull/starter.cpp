// Assignment: backface culling (E9). Replace each TODO; keep the function's signature and what
// it puts in the witness (pipeline/witness.h): the trace's records are written from it, and the
// grader compares them with the reference's, field by field.
// Build it in your kit, where this file is cull.cpp at the top:
//   cmake -S . -B build && cmake --build build && ./grade.sh run
// See lessons/assignments/cull/README.md for what is graded.
//
// As it is, this starter keeps every polygon: back faces are drawn too (visibly wrong wherever a
// back face is drawn after the front face hiding it, and wherever the z-buffer is not needed).
#include "pipeline/stages.h"

namespace pt {

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
// `witness` is null unless the run is traced: then each polygon the trace shows gets an entry.
CullOut cull_stage(const Scene& scene, const WorldOut& world, const EyeOut& eye,
                   CullWitness* witness, CullOut /*reuse*/) {
  const Topology& t = world.topology;
  CullOut out;
  out.visible.reserve(t.polygons());
  std::vector<dvec3> p;
  for (uint32_t id = 0; id < t.polygons(); ++id) {
    const Object& obj = scene.objects[t.object[id]];
    if (!obj.cull) {
      out.visible.push_back(id);
      if (witness && witness->filter.polygon(id))
        witness->polygons.push_back({id, true, dvec3(0.0), dvec3(0.0), dvec3(0.0), 0.0, 0.0, true});
      continue;
    }
    p.clear();  // the polygon's corners in eye space, in order
    for (uint32_t v : t.corners(id)) p.push_back(eye.positions[v]);
    // A mirrored object (det M_world < 0), or one whose front faces run counter-clockwise, turns
    // Np round so that its outside stays its outside: multiply Np by orient.
    const double orient = world.orientation[t.object[id]] * (obj.front_ccw ? -1.0 : 1.0);
    // TODO (E9): Newell's normal, Np = sum over i of (Pi - P0) x (Pi+1 - P0), times orient.
    dvec3 Np(0.0);
    // TODO (E9): V = E - P0, with the eye E at the origin of eye space.
    dvec3 V(0.0);
    const double d = glm::dot(Np, V);
    // TODO (E9): visible iff Np . V > 0. The starter keeps everything.
    const bool visible = true;
    if (visible) out.visible.push_back(id);
    if (witness && witness->filter.polygon(id))
      witness->polygons.push_back({id, false, p[0], Np, V, d, orient, visible});
  }
  return out;
}

}  // namespace pt
