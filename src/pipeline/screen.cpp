// Step 5: perspective division (E14) and the viewport (E15).
// Its records (records/screen.cpp) need nothing from inside the loop: they are made from its
// output.
#include "base/parallel.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {

ScreenOut screen_stage(const Scene& scene, const ClipOut& clip, ScreenOut out) {
  const double W = scene.width, H = scene.height;
  out.clear();
  out.share_polygons(clip);  // viewed, not copied: run_pipeline keeps `clip` beside `out`
  // The values unchanged: E26 divides them by w only where they are interpolated.
  out.share_values(clip);
  out.vertices.resize(clip.vertices.size());  // E14 and E15 once per vertex, not per corner
  parallel_for(clip.vertices.size(), 8192, false, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const dvec4& p = clip.vertices[i].p;
      const double inv_w = 1.0 / p.w;  // w >= h > 0 after the near plane
      const double xs = p.x * inv_w, ys = p.y * inv_w, zs = p.z * inv_w;  // E14
      out.vertices[i] = {(xs + 1) / 2 * W, (1 - ys) / 2 * H, zs, inv_w};  // E15
    }
  });
  return out;
}

}  // namespace pt
