// The lecture's pipeline, one function per step, each in the file named after it:
//   out = stage(in, ..., witness or nullptr)
// A null witness means the stage is not traced and notes nothing; a traced run's recorders
// (records/) turn the witnesses and the outputs into the trace's records. `reuse` is the stage's
// output of the previous run, if any: it is refilled in place, so its buffers need no new memory
// (see types.h). Untraced, a stage may share its work out to several threads (parallel.h).
#pragma once
#include "pipeline/types.h"
#include "pipeline/witness.h"
#include "plan/plan.h"

namespace pt {

// The vertices a trace shows: those of the polygons it shows (all, unless --polygons).
std::vector<bool> traced_vertices(const Topology& topology, const TraceFilter& filter);

// E1-E5, E7, E8
WorldOut world_stage(const Scene& scene, const Plan& plan, WorldWitness* witness,
                     WorldOut reuse = {});
// The eye and screen stages need no witness: their records are made from their outputs.
// E6
EyeOut eye_stage(const Scene& scene, const WorldOut& world, EyeOut reuse = {});
// Traced, the cull, clip, raster and depth stages fill `witness` (null: untraced); records/ writes
// their records.
CullOut cull_stage(const Scene& scene, const WorldOut& world, const EyeOut& eye,
                   CullWitness* witness,
                   // E9
                   CullOut reuse = {});
ClipOut clip_stage(const Scene& scene, const Plan& plan, const WorldOut& world, const EyeOut& eye,
                   // E10-E13
                   const CullOut& cull, ClipWitness* witness, ClipOut reuse = {});
// E14, E15. Its polygons are views of clip's (and clip's may be views of the world's and the
// cull's): keep those outputs as long as this one, as run_pipeline does.
ScreenOut screen_stage(const Scene& scene, const ClipOut& clip, ScreenOut reuse = {});
// E16, E17
RasterOut raster_stage(const Scene& scene, const ScreenOut& screen, RasterWitness* witness,
                       RasterOut reuse = {});
DepthOut depth_stage(const Scene& scene, const Plan& plan, const ScreenOut& screen,
                     const RasterOut& raster,
                     // E18, E19
                     DepthWitness* witness, DepthOut reuse = {});
// The attributes of span `span` at the centre of pixel column i (E21; E26 when perspective):
// raster.layout.count values into v (room for raster.stride).
void interpolate_at(const RasterOut& raster, uint32_t span, int32_t i, double* v);
Frame shade_stage(const Scene& scene, const Plan& plan, const WorldOut& world,
                  const ScreenOut& screen,
                  // E24, E25
                  const RasterOut& raster, const DepthOut& depth, ShadeWitness* witness,
                  Frame reuse = {});

}  // namespace pt
