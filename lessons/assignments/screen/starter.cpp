// Assignment: perspective division and the viewport (E14, E15). Replace each TODO; keep the
// function's signature and the trace record it writes (the grader compares your record with the
// reference's, field by field). Build it in your kit,
// where this file is screen.cpp at the top: cmake -S . -B build && cmake --build build && ./grade.sh run
// See lessons/assignments/screen/README.md for what is graded.
//
// As it is, this starter neither divides nor maps to pixels: every polygon lands, undivided, in
// the few pixels around the image's top-left corner.
#include "pipeline/stages.h"

namespace pt {

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
ScreenOut screen_stage(const Scene& scene, const ClipOut& clip, StageLog* log, ScreenOut /*reuse*/) {
  const double W = scene.width, H = scene.height;
  ScreenOut out;
  out.vertices.reserve(clip.vertices.size());
  out.offsets = clip.offsets;
  out.ids = clip.ids;
  out.attributes = clip.attributes;  // unchanged: E26 divides them by w only where they are interpolated
  out.layout = clip.layout;
  for (const ClipVertex& v : clip.vertices) {
    // TODO (E14): the perspective division, xs = x/w, ys = y/w, zs = z/w (after clipping,
    // w >= h > 0); keep inv_w = 1/w, which perspective-correct interpolation needs (E26).
    // The starter does not divide.
    const double inv_w = 1.0;
    const double xs = v.p.x * inv_w, ys = v.p.y * inv_w, zs = v.p.z * inv_w;
    // TODO (E15): the viewport, px = (xs + 1)/2 W, py = (1 - ys)/2 H (row 0 at the top), depth zs.
    // The starter puts xs, ys where the pixel coordinates go.
    out.vertices.push_back({xs, ys, zs, inv_w});
  }
  (void)W, (void)H;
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
