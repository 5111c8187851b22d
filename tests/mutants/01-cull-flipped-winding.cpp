// Mutant 01 of the mutation test (issue 5): src/pipeline/cull.cpp with one classic bug planted,
// the winding flipped: Np is turned round, so counter-clockwise faces count as front faces
// (BUG below).
// Everything else is the reference stage as it was when this copy was made; the grader must
// catch the bug at the cull stage with a one-line reason (tests/mutants/run.sh).
// Step 3: backface elimination in eye space (E9).
#include "pipeline/stages.h"
#include "pipeline/transforms.h"

namespace pt {

CullOut cull_stage(const Scene& scene, const WorldOut& world, const EyeOut& eye, StageLog* log, CullOut /*reuse*/) {
  const Topology& t = world.topology;
  CullOut out;
  out.visible.reserve(t.polygons());
  std::vector<dvec3> p;
  for (uint32_t id = 0; id < t.polygons(); ++id) {
    const Object& obj = scene.objects[t.object[id]];
    if (!obj.cull) {
      out.visible.push_back(id);
      if (log && log->polygon(id))
        log->add({{"polygon", id}, {"object", t.object[id]}, {"face", t.face[id]}, {"verdict", "kept"}, {"why", "culling is off for this object"}});
      continue;
    }
    p.clear();
    for (uint32_t k = t.offsets[id]; k < t.offsets[id + 1]; ++k) p.push_back(eye.positions[t.corners[k]]);
    // A mirrored object, or one whose front faces run counter-clockwise, turns Np around so
    // that its outside stays its outside.
    double orient = world.orientation[t.object[id]] * (obj.front_ccw ? -1.0 : 1.0);
    dvec3 Np = newell_normal(p) * -orient;  // BUG: the winding flipped (the reference multiplies by orient)
    dvec3 V = -p[0];  // E - P0 with the eye at the origin
    double d = glm::dot(Np, V);
    bool visible = d > 0;
    if (visible) out.visible.push_back(id);
    if (log && log->polygon(id)) {
      ojson rec = {{"polygon", id}, {"object", t.object[id]}, {"face", t.face[id]}, {"eq", "E9"},
                   {"P0", arr(p[0])}, {"Np", arr(Np)}, {"V", arr(V)}, {"Np_dot_V", d},
                   {"verdict", visible ? "visible" : "culled"}};
      if (orient < 0) rec["orientation"] = -1;
      log->add(rec);
    }
  }
  if (log) log->set("eq", ojson::array({"E9"}));
  return out;
}

}  // namespace pt
