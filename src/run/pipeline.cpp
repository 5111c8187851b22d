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

// A stage that witnesses: untraced (no log), run with no witness; traced, run with one, then
// its recorder turns the witness and the output into the stage's records.
template <class Witness, class Run, class Record>
auto witnessed(StageLog* log, Run&& run, Record&& record) {
  if (!log) return run(static_cast<Witness*>(nullptr));
  Witness seen(log->filter());
  auto out = run(&seen);
  record(out, seen, *log);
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
    return witnessed<WorldWitness>(
        S(Stage::World),
        [&](WorldWitness* w) { return world_stage(scene, plan, w, std::move(o.world)); },
        [&](const WorldOut& out, const WorldWitness& w, StageLog& log) {
          record_world(scene, plan, out, w, log);
        });
  });
  o.eye = timed(t[1], [&] {
    EyeOut out = eye_stage(scene, o.world, std::move(o.eye));
    if (StageLog* log = S(Stage::Eye)) record_eye(scene, o.world, out, *log);
    return out;
  });
  o.cull = timed(t[2], [&] {
    return witnessed<CullWitness>(
        S(Stage::Cull),
        [&](CullWitness* w) { return cull_stage(scene, o.world, o.eye, w, std::move(o.cull)); },
        [&](const CullOut&, const CullWitness& w, StageLog& log) { record_cull(o.world, w, log); });
  });
  o.clip = timed(t[3], [&] {
    return witnessed<ClipWitness>(
        S(Stage::Clip),
        [&](ClipWitness* w) {
          return clip_stage(scene, plan, o.world, o.eye, o.cull, w, std::move(o.clip));
        },
        [&](const ClipOut&, const ClipWitness& w, StageLog& log) {
          record_clip(plan, o.world, o.eye, w, log);
        });
  });
  o.screen = timed(t[4], [&] {
    ScreenOut out = screen_stage(scene, o.clip, std::move(o.screen));
    if (StageLog* log = S(Stage::Screen)) record_screen(scene, o.clip, out, *log);
    return out;
  });
  o.raster = timed(t[5], [&] {
    return witnessed<RasterWitness>(
        S(Stage::Raster),
        [&](RasterWitness* w) { return raster_stage(scene, o.screen, w, std::move(o.raster)); },
        [&](const RasterOut& out, const RasterWitness& w, StageLog& log) {
          record_raster(scene, out, w, log);
        });
  });
  o.depth = timed(t[6], [&] {
    StageLog* log = S(Stage::Depth);
    return witnessed<DepthWitness>(
        log,
        [&](DepthWitness* w) {
          // the z-buffer pictures, taken as it runs
          if (w) watch_depth(scene, o.screen, o.raster, *log, *w);
          return depth_stage(scene, plan, o.screen, o.raster, w, std::move(o.depth));
        },
        [&](const DepthOut& out, const DepthWitness& w, StageLog& l) {
          record_depth(scene, plan, o.raster, out, w, l);
        });
  });
  r.frame = timed(t[7], [&] {
    return witnessed<ShadeWitness>(
        S(Stage::Shade),
        [&](ShadeWitness* w) {
          return shade_stage(scene, plan, o.world, o.screen, o.raster, o.depth, w,
                             std::move(r.frame));
        },
        [&](const Frame&, const ShadeWitness& w, StageLog& log) {
          record_shade(scene, o.world, o.screen, o.raster, w, log);
        });
  });
  // Not a lecture step: with several samples per pixel, average them into the image.
  if (scene.sample_side() > 1)
    r.image = resolve(r.frame, scene.sample_side());
  else
    r.image = Frame{};
}

}  // namespace pt
