// Runs the stages in order: scene -> plan -> stages -> frame and trace. Data flows one way.
#pragma once
#include <array>
#include <string>

#include "pipeline/types.h"
#include "plan/plan.h"
#include "trace/recorder.h"

namespace pt {

// Every stage's output of one run, kept for the pictures of a trace and for tests.
struct StageOutputs {
  WorldOut world;
  EyeOut eye;
  CullOut cull;
  ClipOut clip;
  ScreenOut screen;
  RasterOut raster;
  DepthOut depth;
};

struct RunResult {
  StageOutputs stages;
  Frame frame;  // on the sample grid (the image itself with one sample per pixel)
  Frame image;  // with several samples per pixel: the frame resolved to the image's size
  const Frame& output() const { return image.width ? image : frame; }
  std::array<double, kStageCount> seconds{};  // wall time per stage
};

RunResult run_pipeline(const Scene& scene, const Plan& plan, Recorder& recorder);
// The same into `result`, whose buffers (the last run's outputs) are refilled: rendering
// frame after frame, the second and later runs allocate no frame-size memory.
void run_pipeline(const Scene& scene, const Plan& plan, Recorder& recorder, RunResult& result);

}  // namespace pt
