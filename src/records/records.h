// The stages' recorders: each turns what its stage witnessed (pipeline/witness.h), with the
// stage's inputs and output, into the stage's trace records. The stages compute; these write.
#pragma once
#include "pipeline/stages.h"
#include "plan/plan.h"
#include "trace/recorder.h"

namespace pt {

// E24's terms as the trace shows them (world and shade stages).
ojson reflection_json(const ReflectionTerms& terms);

// 01-world.json: each object's transformations (E2-E5) and normal matrix (E7, E8), each traced
// vertex in model and world space with its normal (E23 or E7) and, when Gouraud, E24's terms;
// each traced polygon's face normal and centroid.
void record_world(const Scene& scene, const Plan& plan, const WorldOut& world,
                  const WorldWitness& witness, StageLog& log);
// 02-eye.json: the camera's frame (E6) and each traced vertex in world and eye space.
void record_eye(const Scene& scene, const WorldOut& world, const EyeOut& eye, StageLog& log);
// 03-cull.json: each polygon's Np . V (E9) and verdict.
void record_cull(const WorldOut& world, const CullWitness& witness, StageLog& log);
// 04-clip.json: E10's inputs and outputs and E11's values for each polygon shown, E12's
// verdict, and E13 plane by plane with each crossing.
void record_clip(const Plan& plan, const WorldOut& world, const EyeOut& eye,
                 const ClipWitness& witness, StageLog& log);
// 05-screen.json: each traced polygon's corners in clip, NDC (E14) and pixel (E15) coordinates.
void record_screen(const Scene& scene, const ClipOut& clip, const ScreenOut& screen, StageLog& log);
// 06-raster.json: each traced polygon's corners as E17 sees them, and each of its spans inside
// the window (E16's edges on that scanline, the span's pixels, and its ends' depth and values).
void record_raster(const Scene& scene, const RasterOut& raster, const RasterWitness& witness,
                   StageLog& log);
// 08-shade.json: how each traced polygon is shaded (E25's terms when flat), and every fragment
// in the window with its interpolated values (E21, E26), E24's terms (Phong) and colour.
void record_shade(const Scene& scene, const WorldOut& world, const ScreenOut& screen,
                  const RasterOut& raster, const ShadeWitness& witness, StageLog& log);
// 07-depth.json. The z-buffer pictures after every few polygons (--snapshot-every) are taken while
// the stage runs: watch_depth sets the witness's hook that takes them. record_depth writes each
// polygon's fragments, kept and rejected (E19), the window's fragments, and the final z-buffer.
void watch_depth(const Scene& scene, const ScreenOut& screen, const RasterOut& raster,
                 StageLog& log, DepthWitness& witness);
void record_depth(const Scene& scene, const Plan& plan, const RasterOut& raster,
                  const DepthOut& depth, const DepthWitness& witness, StageLog& log);

}  // namespace pt
