// bench/timing.h, the one measuring method of every bench command: the spread of a set of runs
// worked out by hand, and what time_interleaved leaves behind (each contender timed, its last
// run's outputs the same as a run of its own). Times themselves are not checked: benchmarks,
// not timed tests.
#include <doctest/doctest.h>

#include "bench/timing.h"
#include "cli_helpers.h"
#include "pipeline/parallel.h"
#include "plan/plan.h"
#include "scene/knobs.h"
#include "scene/load.h"

TEST_CASE("timing: a spread is the median and the fastest and slowest run") {
  const pt::Spread odd = pt::spread_of({5, 1, 9, 3, 7});
  CHECK(odd.median == 5);
  CHECK(odd.min == 1);
  CHECK(odd.max == 9);
  const pt::Spread even = pt::spread_of({4, 1, 3, 2});
  CHECK(even.median == 2.5);  // the mean of the middle two, 2 and 3
  CHECK(even.min == 1);
  CHECK(even.max == 4);
  // Faster only where the ranges do not meet; meeting at one value is overlapping.
  const pt::Spread a{1.0, 0.9, 1.1}, b{1.3, 1.2, 1.4}, c{1.15, 1.1, 1.2};
  CHECK(a.faster_than(b));
  CHECK(!b.faster_than(a));
  CHECK(!a.overlaps(b));
  CHECK(a.overlaps(c));  // 1.1 is in both
  CHECK(!a.faster_than(c));
  CHECK(!c.faster_than(a));
}

TEST_CASE("timing: interleaved contenders are each timed and keep their own last run") {
  const pt::Scene scene = pt::load_scene(std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json");
  pt::Scene flat = scene;
  pt::set_knob(flat, "shading", "none");
  const pt::Plan plan = pt::make_plan(scene), flat_plan = pt::make_plan(flat);
  std::vector<pt::Contender> c(2);
  c[0].scene = &scene, c[0].plan = &plan;
  c[1].scene = &flat, c[1].plan = &flat_plan;
  pt::time_interleaved(c, pt::TimingMethod{3, 1});
  for (const pt::Contender& k : c) {
    CHECK(k.timing.total.min > 0);
    CHECK(k.timing.total.min <= k.timing.total.median);
    CHECK(k.timing.total.median <= k.timing.total.max);
    for (const pt::Spread& s : k.timing.stage) CHECK(s.min <= s.max);
  }
  // Each one's buffers hold its own image, as a fresh run of it alone makes (by a second method:
  // run_pipeline with new buffers).
  pt::Recorder off;
  CHECK(c[0].result.frame.rgb == pt::run_pipeline(scene, plan, off).frame.rgb);
  CHECK(c[1].result.frame.rgb == pt::run_pipeline(flat, flat_plan, off).frame.rgb);
  CHECK(c[0].result.frame.rgb != c[1].result.frame.rgb);
}

TEST_CASE("timing: every bench states its method, its threads (1 unless --threads says) and its runs") {
  Scratch s("timing-method");
  const std::string scene = quote(std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json");
  Run plain = pipetrace("bench " + scene + " --runs 2", s);
  REQUIRE_MESSAGE(plain.code == 0, plain.err);
  CHECK(plain.out.find("timing: median and range (fastest-slowest) of 2 timed runs") != std::string::npos);
  CHECK(plain.out.find("; 1 thread;") != std::string::npos);
  CHECK(plain.out.find("buffers reused") != std::string::npos);
  Run two = pipetrace("bench " + scene + " --runs 1 --threads 2", s);
  REQUIRE_MESSAGE(two.code == 0, two.err);
  CHECK(two.out.find("; 2 threads;") != std::string::npos);
  Run dflt = pipetrace("bench " + scene, s);
  CHECK(dflt.out.find("of 9 timed runs") != std::string::npos);
  Run scaling = pipetrace("bench --scaling --threads 2", s);
  CHECK(scaling.code == 1);
  CHECK(scaling.err.find("--threads goes with a SCENE file") != std::string::npos);
}
