// `pipetrace bench --accuracy SCENE -o DIR`: what accuracy costs in time. Every accuracy knob,
// one setting at a time from the scene as written (the baseline), is rendered, timed (untraced,
// by bench/timing.h's method: the settings interleaved, the baseline first and again last) and
// measured against the ray-cast reference (accuracy/reference.h) with the metrics of
// accuracy/metrics.h. Prints a table; writes DIR/accuracy.json, DIR/accuracy.svg (error against
// time, the Pareto front drawn), the reference image and each setting's image and error image as
// PNG.
#pragma once
#include <string>

#include "bench/timing.h"
#include "scene/scene.h"

namespace pt {

struct AccuracyBenchOptions {
  int runs = TimingMethod{}.runs;  // timed runs per setting (bench/timing.h)
  int reference_rays = 4;          // k: k x k rays per pixel for the reference
  bool full_plan = false;
};

int run_accuracy_bench(const Scene& scene, const std::string& out_dir,
                       const AccuracyBenchOptions& options);

}  // namespace pt
