#include "run/pipeline.h"

#include <chrono>

#include "frame/resolve.h"
#include "pipeline/stages.h"
#include "records/records.h"

namespace pt {
namespace {

template <class F>
auto timed(double& seconds, F&& f) {
  auto t0 = std::chrono::steady_clock::now();
  auto out = f();
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

RunResult run_pipeline(const Scene& scene, const Plan& plan, Recorder& rec) {
  RunResult r;
  run_pipeline(scene, plan, rec, r);
  return r;
}

// Each stage is handed its output of the last run (moved in, refilled, moved back).
void run_pipeline(const Scene& scene, const Plan& plan, Recorder& rec, RunResult& r) {
  auto& t = r.seconds;
  auto S = [&](Stage s) { return rec.stage(s); };
  StageOutputs& o = r.stages;
  o.world = timed(t[0], [&] {
    StageLog* log = S(Stage::World);
    if (!log) return world_stage(scene, plan, nullptr, std::move(o.world));
    WorldWitness seen(log->filter());
    WorldOut out = world_stage(scene, plan, &seen, std::move(o.world));
    record_world(scene, plan, out, seen, *log);
    return out;
  });
  o.eye = timed(t[1], [&] {
    EyeOut out = eye_stage(scene, o.world, std::move(o.eye));
    if (StageLog* log = S(Stage::Eye)) record_eye(scene, o.world, out, *log);
    return out;
  });
  o.cull = timed(t[2], [&] {
    StageLog* log = S(Stage::Cull);
    if (!log) return cull_stage(scene, o.world, o.eye, nullptr, std::move(o.cull));
    CullWitness seen(log->filter());
    CullOut out = cull_stage(scene, o.world, o.eye, &seen, std::move(o.cull));
    record_cull(o.world, seen, *log);
    return out;
  });
  o.clip = timed(t[3], [&] {
    StageLog* log = S(Stage::Clip);
    if (!log) return clip_stage(scene, plan, o.world, o.eye, o.cull, nullptr, std::move(o.clip));
    ClipWitness seen{log->filter()};
    ClipOut out = clip_stage(scene, plan, o.world, o.eye, o.cull, &seen, std::move(o.clip));
    record_clip(plan, o.world, o.eye, seen, *log);
    return out;
  });
  o.screen = timed(t[4], [&] {
    ScreenOut out = screen_stage(scene, o.clip, std::move(o.screen));
    if (StageLog* log = S(Stage::Screen)) record_screen(scene, o.clip, out, *log);
    return out;
  });
  o.raster = timed(t[5], [&] {
    StageLog* log = S(Stage::Raster);
    if (!log) return raster_stage(scene, o.screen, nullptr, std::move(o.raster));
    RasterWitness seen(log->filter());
    RasterOut out = raster_stage(scene, o.screen, &seen, std::move(o.raster));
    record_raster(scene, out, seen, *log);
    return out;
  });
  o.depth = timed(t[6], [&] {
    StageLog* log = S(Stage::Depth);
    if (!log) return depth_stage(scene, plan, o.screen, o.raster, nullptr, std::move(o.depth));
    DepthWitness seen(log->filter());
    watch_depth(scene, o.screen, o.raster, *log, seen);
    DepthOut out = depth_stage(scene, plan, o.screen, o.raster, &seen, std::move(o.depth));
    record_depth(scene, plan, o.raster, out, seen, *log);
    return out;
  });
  r.frame = timed(t[7], [&] {
    StageLog* log = S(Stage::Shade);
    if (!log) return shade_stage(scene, plan, o.world, o.screen, o.raster, o.depth, nullptr, std::move(r.frame));
    ShadeWitness seen(log->filter());
    Frame out = shade_stage(scene, plan, o.world, o.screen, o.raster, o.depth, &seen, std::move(r.frame));
    record_shade(scene, o.world, o.screen, o.raster, seen, *log);
    return out;
  });
  // Not a lecture step: with several samples per pixel, average them into the image.
  if (scene.sample_side() > 1) r.image = resolve(r.frame, scene.sample_side());
  else r.image = Frame{};
}

}  // namespace pt
