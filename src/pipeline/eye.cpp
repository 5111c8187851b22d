// Step 2: the scene is seen from the camera, in the lecture's left-handed eye space.
#include "pipeline/stages.h"
#include "pipeline/transforms.h"

namespace pt {

EyeOut eye_stage(const Scene& scene, const WorldOut& world, StageLog* log) {
  const ViewFrame view = view_matrix(scene.camera);  // E6
  EyeOut out;
  out.positions.reserve(world.positions.size());
  for (const dvec3& p : world.positions) out.positions.push_back(dvec3(view.matrix * dvec4(p, 1.0)));
  if (log) {
    log->set("eq", ojson::array({"E6"}));
    log->set("camera", {{"C", arr(view.C)}, {"U", arr(view.U)}, {"V", arr(view.V)}, {"N", arr(view.N)},
                        {"M_view", rows(view.matrix)}});
    if (const auto& st = scene.camera.state)  // an animated camera: where its keys put it now
      log->set("animation", {{"frame", st->frame}, {"t", st->t}, {"tracks", st->tracks}});
    const std::vector<bool> wanted = traced_vertices(world.topology, *log);
    for (size_t v = 0; v < out.positions.size(); ++v)
      if (wanted[v]) log->add({{"vertex", v}, {"eq", "E6"}, {"world", arr(world.positions[v])}, {"eye", arr(out.positions[v])}});
  }
  return out;
}

}  // namespace pt
