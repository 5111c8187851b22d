// The screen stage's records, from its input and output (the stage itself: pipeline/screen.cpp).
#include "records/records.h"

namespace pt {

void record_screen(const Scene& scene, const ClipOut& clip, const ScreenOut& screen,
                   StageLog& log) {
  log.set("eq", ojson::array({"E14", "E15"}));
  log.set("viewport", {{"width", scene.width}, {"height", scene.height}});
  for (size_t k = 0; k < screen.size(); ++k) {
    if (!log.polygon(screen.ids[k])) continue;
    ojson verts = ojson::array();
    for (uint32_t i : screen.corners(k)) {
      const dvec4& c = clip.vertices[i].p;
      const ScreenVertex& s = screen.vertices[i];
      const double inv_w = s.inv_w;  // E14 again with the stage's own 1/w: the same products
      verts.push_back({{"clip", arr(c)},
                       {"ndc", {c.x * inv_w, c.y * inv_w, c.z * inv_w}},
                       {"pixel", {s.x, s.y}},
                       {"inv_w", inv_w}});
      if (screen.layout.count)
        verts.back()["attributes"] = screen.layout.named(screen.attributes_of(i));
    }
    log.add(
        {{"polygon", screen.ids[k]}, {"eq", "E14"}, {"eq_viewport", "E15"}, {"vertices", verts}});
  }
}

}  // namespace pt
