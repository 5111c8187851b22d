// Mutant 04 of the mutation test (issue 5): src/pipeline/screen.cpp with one classic bug planted,
// y not flipped: py = (1 + ys)/2 H instead of E15's (1 - ys)/2 H, so the picture is upside
// down (BUG below).
// Everything else is the reference stage as it was when this copy was made; the grader must
// catch the bug at the screen stage with a one-line reason (tests/mutants/run.sh).
// Step 5: perspective division (E14) and the viewport (E15).
#include "pipeline/stages.h"
#include "pipeline/transforms.h"

namespace pt {

ScreenOut screen_stage(const Scene& scene, const ClipOut& clip, StageLog* log, ScreenOut /*reuse*/) {
  const double W = scene.width, H = scene.height;
  ScreenOut out;
  out.vertices.reserve(clip.vertices.size());
  out.offsets = clip.offsets;
  out.ids = clip.ids;
  out.attributes = clip.attributes;  // unchanged: E26 divides them by w only where they are interpolated
  out.layout = clip.layout;
  for (const ClipVertex& v : clip.vertices) {
    const double inv_w = 1.0 / v.p.w;  // w >= h > 0 after the near plane
    const double xs = v.p.x * inv_w, ys = v.p.y * inv_w, zs = v.p.z * inv_w;  // E14
    out.vertices.push_back({(xs + 1) / 2 * W, (1 + ys) / 2 * H, zs, inv_w});   // BUG: y not flipped (E15: (1 - ys) / 2 * H)
  }
  if (log) {
    log->set("eq", ojson::array({"E14", "E15"}));
    log->set("viewport", {{"width", scene.width}, {"height", scene.height}});
    for (size_t k = 0; k < out.size(); ++k) {
      if (!log->polygon(out.ids[k])) continue;
      ojson verts = ojson::array();
      for (uint32_t i = out.offsets[k]; i < out.offsets[k + 1]; ++i) {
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
