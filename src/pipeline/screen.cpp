// Step 5: perspective division (E14) and the viewport (E15).
#include "base/parallel.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {

ScreenOut screen_stage(const Scene& scene, const ClipOut& clip, StageLog* log, ScreenOut out) {
  if constexpr (!kTracing) log = nullptr;  // tracing compiled out: the traced branches below go too
  const double W = scene.width, H = scene.height;
  out.clear();
  out.offsets = clip.offsets;  // copies into the buffers kept from the last run
  out.ids = clip.ids;
  out.attributes = clip.attributes;  // unchanged: E26 divides them by w only where they are interpolated
  out.layout = clip.layout;
  out.vertices.resize(clip.vertices.size());
  parallel_for(clip.vertices.size(), 8192, log != nullptr, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const dvec4& p = clip.vertices[i].p;
      const double inv_w = 1.0 / p.w;  // w >= h > 0 after the near plane
      const double xs = p.x * inv_w, ys = p.y * inv_w, zs = p.z * inv_w;  // E14
      out.vertices[i] = {(xs + 1) / 2 * W, (1 - ys) / 2 * H, zs, inv_w};   // E15
    }
  });
  if (log) {
    log->set("eq", ojson::array({"E14", "E15"}));
    log->set("viewport", {{"width", scene.width}, {"height", scene.height}});
    for (size_t k = 0; k < out.size(); ++k) {
      if (!log->polygon(out.ids[k])) continue;
      ojson verts = ojson::array();
      for (uint32_t i : out.corners(k)) {
        const dvec4& c = clip.vertices[i].p;
        const ScreenVertex& s = out.vertices[i];
        const double inv_w = s.inv_w;  // the same product the stage computed
        verts.push_back({{"clip", arr(c)}, {"ndc", {c.x * inv_w, c.y * inv_w, c.z * inv_w}}, {"pixel", {s.x, s.y}}, {"inv_w", inv_w}});
        if (out.layout.count) verts.back()["attributes"] = out.layout.named(&out.attributes[size_t(i) * out.layout.count]);
      }
      log->add({{"polygon", out.ids[k]}, {"eq", "E14"}, {"eq_viewport", "E15"}, {"vertices", verts}});
    }
  }
  return out;
}

}  // namespace pt
