// Step 2: the scene is seen from the camera, in the lecture's left-handed eye space.
#include "base/parallel.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {

EyeOut eye_stage(const Scene& scene, const WorldOut& world, StageLog* log, EyeOut out) {
  if constexpr (!kTracing) log = nullptr;  // tracing compiled out: the traced branches below go too
  const ViewFrame view = view_matrix(scene.camera);  // E6
  out.clear();
  out.positions.resize(world.positions.size());
  parallel_for(out.positions.size(), 8192, log != nullptr, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) out.positions[v] = dvec3(view.matrix * dvec4(world.positions[v], 1.0));
  });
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
