// The eye stage's records, from its input and output (the stage itself: pipeline/eye.cpp).
#include "records/records.h"
#include "scene/transforms.h"

namespace pt {

void record_eye(const Scene& scene, const WorldOut& world, const EyeOut& eye, StageLog& log) {
  const ViewFrame view = view_matrix(scene.camera);  // E6, as the stage built it
  log.set("eq", ojson::array({"E6"}));
  log.set("camera", {{"C", arr(view.C)},
                     {"U", arr(view.U)},
                     {"V", arr(view.V)},
                     {"N", arr(view.N)},
                     {"M_view", rows(view.matrix)}});
  if (const auto& st = scene.camera.state)  // an animated camera: where its keys put it now
    log.set("animation", {{"frame", st->frame}, {"t", st->t}, {"tracks", st->tracks}});
  const std::vector<bool> wanted = traced_vertices(world.topology, log.filter());
  for (size_t v = 0; v < eye.positions.size(); ++v)
    if (wanted[v])
      log.add({{"vertex", v},
               {"eq", "E6"},
               {"world", arr(world.positions[v])},
               {"eye", arr(eye.positions[v])}});
}

}  // namespace pt
