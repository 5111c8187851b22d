#pragma once
#include "plan/plan.h"
#include "scene/scene.h"

namespace pt {
// Prints each stage's median time over `runs` runs, untraced and traced; returns the exit code.
int run_bench(const Scene& scene, const Plan& plan, int runs);
}
