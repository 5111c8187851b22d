// bench/timing.h, the one measuring method of every bench command: the spread of a set of runs
// worked out by hand, and what time_interleaved leaves behind (each contender timed, its last
// run's outputs the same as a run of its own). Times themselves are not checked: benchmarks,
// not timed tests.
#include <doctest/doctest.h>

#include "base/parallel.h"
#include "bench/timing.h"
#include "cli_helpers.h"
#include "plan/plan.h"
#include "scene/knobs.h"
#include "scene/load.h"

TEST_CASE(
    "timing: a spread is the median and the range of the runs, from 5 runs on without the fastest and slowest") {
  const pt::Spread three = pt::spread_of({5, 1, 9});  // under 5 runs: all of them
  CHECK(three.median == 5);
  CHECK(three.low == 1);
  CHECK(three.high == 9);
  const pt::Spread even = pt::spread_of({4, 1, 3, 2});
  CHECK(even.median == 2.5);  // the mean of the middle two, 2 and 3
  CHECK(even.low == 1);
  CHECK(even.high == 4);
  // Nine runs, one slowed down by another program (40) and one lucky (0.5): neither widens it.
  const pt::Spread nine = pt::spread_of({1.2, 1.0, 40, 1.1, 0.5, 1.3, 1.05, 1.15, 1.25});
  CHECK(nine.median == 1.15);
  CHECK(nine.low == 1.0);
  CHECK(nine.high == 1.3);
  // Faster only where the spreads do not meet; meeting at one value is overlapping.
  const pt::Spread a{1.0, 0.9, 1.1}, b{1.3, 1.2, 1.4}, c{1.15, 1.1, 1.2};
  CHECK(a.faster_than(b));
  CHECK(!b.faster_than(a));
  CHECK(!a.overlaps(b));
  CHECK(a.overlaps(c));  // 1.1 is in both
  CHECK(!a.faster_than(c));
  CHECK(!c.faster_than(a));
  CHECK(pt::range_text(a, 1e3) == "(900.000-1100.000)");
  CHECK(pt::range_text(a, 1, 2) == "(0.90-1.10)");
}

TEST_CASE("timing: the Pareto front counts a time faster only where the spreads do not meet") {
  // Worked out by hand. base: 3.0 (2.85-3.3), error 0.030.
  //   quick: 2.9 (2.7-3.2), error 0.045: its median is ahead, but the spreads meet, so it is only
  //     as fast, and base (less error) beats it: off the front.
  //   cheap: 2.0 (1.9-2.1), error 0.050: faster beyond doubt: on the front.
  //   touch: 3.5 (3.3-3.6), error 0.030: meets base at 3.3, the same error: neither beats the
  //     other (better in neither): on the front.
  //   fine: 5.0 (4.8-5.2), error 0.010: slower beyond doubt, but the least error: on the front.
  //   slow: 5.1 (4.9-5.4), error 0.020: as fast as fine (they meet) and wronger: off.
  const std::vector<pt::Spread> t{{3.0, 2.85, 3.3}, {2.9, 2.7, 3.2}, {2.0, 1.9, 2.1},
                                  {3.5, 3.3, 3.6},  {5.0, 4.8, 5.2}, {5.1, 4.9, 5.4}};
  const std::vector<double> e{0.030, 0.045, 0.050, 0.030, 0.010, 0.020};
  CHECK(pt::pareto_front(t, e) == std::vector<bool>{true, false, true, true, true, false});
}

TEST_CASE("timing: interleaved contenders are each timed and keep their own last run") {
  const pt::Scene scene =
      pt::load_scene(std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json");
  pt::Scene flat = scene;
  pt::set_knob(flat, "shading", "none");
  const pt::Plan plan = pt::make_plan(scene), flat_plan = pt::make_plan(flat);
  std::vector<pt::Contender> c(2);
  c[0].scene = &scene, c[0].plan = &plan;
  c[1].scene = &flat, c[1].plan = &flat_plan;
  std::string order;  // u: an untimed run (warm-ups too), T: a timed one; then the contender
  pt::time_interleaved(c, pt::TimingMethod{3, 1}, [&](size_t k, bool timed) {
    order += (timed ? "T" : "u") + std::to_string(k) + " ";
  });
  // Each warmed up once, then three rounds: in each, every contender's untimed run and then its
  // timed one, A before B.
  CHECK(order == "u0 u1 u0 T0 u1 T1 u0 T0 u1 T1 u0 T0 u1 T1 ");
  for (const pt::Contender& k : c) {
    CHECK(k.timing.total.low > 0);
    CHECK(k.timing.total.low <= k.timing.total.median);
    CHECK(k.timing.total.median <= k.timing.total.high);
    for (const pt::Spread& s : k.timing.stage) CHECK(s.low <= s.high);
  }
  // Each one's buffers hold its own image, as a fresh run of it alone makes (by a second method:
  // run_pipeline with new buffers).
  pt::Recorder off;
  CHECK(c[0].result.frame.rgb == pt::run_pipeline(scene, plan, off).frame.rgb);
  CHECK(c[1].result.frame.rgb == pt::run_pipeline(flat, flat_plan, off).frame.rgb);
  CHECK(c[0].result.frame.rgb != c[1].result.frame.rgb);
}

TEST_CASE(
    "timing: every bench states its method, its threads (1 unless --threads says) and its runs") {
  Scratch s("timing-method");
  const std::string scene =
      quote(std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json");
  Run plain = pipetrace("bench " + scene + " --runs 2", s);
  REQUIRE_MESSAGE(plain.code == 0, plain.err);
  CHECK(
      plain.out.find(
          "timing: median and spread (range of the runs, from 5 on without the fastest and slowest) of 2 timed runs after 1 warm-up;") !=
      std::string::npos);
  CHECK(plain.out.find("; 1 thread;") != std::string::npos);
  CHECK(plain.out.find("buffers kept from run to run") != std::string::npos);
  Run two = pipetrace("bench " + scene + " --runs 1 --threads 2", s);
  REQUIRE_MESSAGE(two.code == 0, two.err);
  CHECK(two.out.find("; 2 threads;") != std::string::npos);
  Run dflt = pipetrace("bench " + scene, s);
  REQUIRE_MESSAGE(dflt.code == 0, dflt.err);
  CHECK(dflt.out.find("of 9 timed runs") != std::string::npos);
  Run scaling = pipetrace("bench --scaling --threads 2", s);
  CHECK(scaling.code == 1);
  CHECK(scaling.err.find("--threads goes with a SCENE file") != std::string::npos);
}
