// Assignment: perspective division and the viewport (E14, E15). Replace each TODO; keep the
// function's signature. When the run is traced, pipetrace writes this stage's records from what
// it returns (the grader compares them with the reference's, field by field). Build it in your kit,
// where this file is screen.cpp at the top: cmake -S . -B build && cmake --build build &&
// ./grade.sh run See lessons/assignments/screen/README.md for what is graded.
//
// As it is, this starter neither divides nor maps to pixels: every polygon lands, undivided, in
// the few pixels around the image's top-left corner.
#include "pipeline/stages.h"

namespace pt {

// The last argument is this stage's output of the previous run, handed back so that its buffers
// can be refilled (the reference does, to save allocating them anew each frame). You may ignore it.
ScreenOut screen_stage(const Scene& scene, const ClipOut& clip, ScreenOut /*reuse*/) {
  const double W = scene.width, H = scene.height;
  ScreenOut out;
  out.vertices.reserve(clip.vertices.size());
  // The same polygons, vertex for vertex; the values unchanged (E26 divides them by w only
  // where they are interpolated).
  out.share_polygons(clip);
  out.share_values(clip);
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
  return out;
}

}  // namespace pt
