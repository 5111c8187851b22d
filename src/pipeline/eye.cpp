// Step 2: the scene is seen from the camera, in the lecture's left-handed eye space.
// Its records (records/eye.cpp) need nothing from inside the loop: they are made from its output.
#include "base/parallel.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {

EyeOut eye_stage(const Scene& scene, const WorldOut& world, EyeOut out) {
  const ViewFrame view = view_matrix(scene.camera);  // E6
  out.clear();
  out.positions.resize(world.positions.size());
  parallel_for(out.positions.size(), 8192, false, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v)
      out.positions[v] = dvec3(view.matrix * dvec4(world.positions[v], 1.0));
  });
  return out;
}

}  // namespace pt
