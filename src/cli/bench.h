#pragma once
#include <string>
#include <vector>

#include "bench/timing.h"
#include "plan/plan.h"
#include "scene/scene.h"

namespace pt {
// Prints each stage's median time over `runs` runs, untraced and traced; returns the exit code.
int run_bench(const Scene& scene, const Plan& plan, int runs);

// `bench --scaling`: the speed benchmark of issue 6, on scenes built in code (no file): an
// icosphere of about 1k, 10k, 100k and 1M triangles (radius 1, 3 units in front of the eye,
// D = 1, F = 10, h = 0.5), Gouraud-lit by one point light and ambient, depth-tested, with
// backface culling on and off, at each image size. Untraced; prints each stage's median time,
// triangles and fragments per second, and Mesa llvmpipe's time on the same scene beside it.
struct ScalingOptions {
  int runs = TimingMethod{}.runs;
  std::vector<int> sizes{1024};  // square images, one row group per size
  bool llvmpipe = true;          // false: pipetrace alone (tools/bench-tracing-overhead)
};
// `sizes` as given on the command line ("256,512,1024"; empty for the default); InputError if bad.
ScalingOptions scaling_options(int runs, const std::string& sizes);
int run_scaling_bench(const ScalingOptions& options);
}  // namespace pt
