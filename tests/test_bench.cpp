// `pipetrace bench --scaling` (issue 6): it runs, every row of the sphere series is there, and
// its counts are right. Times are not checked (benchmarks, not timed tests); the fragment
// counts are, against the sphere's projected disc worked out by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.h"

namespace {

struct Row {
  int size = 0, threads = 0;
  long triangles = 0, fragments = 0, covered = 0;
  bool cull = false;
  std::string llvmpipe, ratio, llvmpipe_covered, agree, total, spread, peak, llvmpipe_peak;
};

// Rows of the table: size, triangles, cull, threads, 8 stages, total, (spread), cpu, Mtri/s,
// Mfrag/s, fragments, peak MB, llvmpipe, (spread), ratio, covered, llvm cov, agree, llvm MB (26
// fields, the first a number).
std::vector<Row> rows(const std::string& out) {
  std::vector<Row> r;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    std::vector<std::string> f;
    for (std::string w; in >> w;) f.push_back(w);
    if (f.size() != 26 || f[0].find_first_not_of("0123456789") != std::string::npos) continue;
    r.push_back({std::stoi(f[0]), std::stoi(f[3]), std::stol(f[1]), std::stol(f[17]),
                 std::stol(f[22]), f[2] == "on", f[19], f[21], f[23], f[24], f[12], f[13], f[18],
                 f[25]});
  }
  return r;
}

}  // namespace

TEST_CASE("bench --scaling: the sphere series, culling on and off, with fragments a disc's worth") {
  Scratch s("bench-scaling");
  Run r = pipetrace("bench --scaling --sizes 64 --runs 1", s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const bool measured = !std::string(PIPETRACE_LLVMPIPE_BINARY).empty();
  CHECK(r.out.find(measured ? "llvmpipe: Mesa's llvmpipe (OSMesa) drawing the same scene"
                            : "llvmpipe: not measured (pipetrace-llvmpipe was not built") !=
        std::string::npos);
  CHECK(r.out.find("(issue 6)") == std::string::npos);  // the quoted constants are gone
  const std::vector<Row> table = rows(r.out);
  // 20 f^2 triangles for f = 7, 22, 71, 224; each with culling on and off, on one thread and
  // (where the machine has more) on all.
  std::map<std::pair<long, bool>, long> one_thread;
  for (const Row& row : table) {
    CHECK(row.size == 64);
    // llvmpipe measured on every row where its comparator was built, and agreeing on the pixels.
    CHECK((row.llvmpipe != "-") == measured);
    CHECK(row.agree == (measured ? "yes" : "-"));
    if (measured) CHECK(std::stod(row.llvmpipe) > 0);
    // The total's spread "(low-high)" holds its median.
    double low = 0, high = 0;
    REQUIRE(std::sscanf(row.spread.c_str(), "(%lf-%lf)", &low, &high) == 2);
    CHECK(low <= std::stod(row.total));
    CHECK(std::stod(row.total) <= high);
    // One sphere: every covered pixel got a front fragment, and without culling a back one too.
    CHECK(row.covered * (row.cull ? 1 : 2) == row.fragments);
    if (row.threads == 1) one_thread[{row.triangles, row.cull}] = row.fragments;
    // Peak resident memory: at least the corner indices the row's mesh alone holds (3 per
    // triangle, 4 bytes each); the comparator's process too, where it ran.
    CHECK(std::stod(row.peak) >= 3.0 * 4 * row.triangles / (1 << 20));
    CHECK(std::stod(row.peak) < 4096);
    if (measured)
      CHECK(std::stod(row.llvmpipe_peak) >= 3.0 * 4 * row.triangles / (1 << 20));
    else
      CHECK(row.llvmpipe_peak == "-");
  }
  for (long f : {7, 22, 71, 224})
    for (bool cull : {true, false}) CHECK(one_thread.count({20 * f * f, cull}) == 1);
  // The sphere (radius 1, centre 3 in front of the eye) is seen under a cone of half-angle
  // asin(1/3): on the view plane (D = 1) a disc of radius tan(asin(1/3)) = 1/sqrt(8), which is
  // (1/sqrt(8)) / h * 32 = 22.627 pixels on a 64-pixel image (h = 0.5): pi r^2 = 1608.5 pixels.
  const double disc = M_PI * std::pow(1 / std::sqrt(8.0) / 0.5 * 32, 2);
  for (long f : {7, 22, 71, 224}) {
    CAPTURE(f);
    const long front = one_thread[{20 * f * f, true}], both = one_thread[{20 * f * f, false}];
    // The tessellated sphere is inscribed in the true one, so its outline is a little smaller
    // (the coarsest, 980 triangles, by well under 1% in radius); a pixel at the rim counts or not.
    CHECK(front < disc * 1.01);
    CHECK(front > disc * (f == 7 ? 0.98 : 0.99));
    // Without culling every pixel inside the outline gets one front and one back fragment:
    // shared edges are drawn exactly once, so exactly twice as many.
    CHECK(both == 2 * front);
  }
  for (const Row& row : table)  // more threads, the same image
    if (row.threads > 1) CHECK(row.fragments == one_thread[{row.triangles, row.cull}]);
}

TEST_CASE("bench --scaling: the sphere series with --no-llvmpipe times pipetrace alone") {
  Scratch s("bench-scaling-alone");
  Run r = pipetrace("bench --scaling --no-llvmpipe --sizes 16 --runs 1", s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  CHECK(r.out.find("llvmpipe: not measured (--no-llvmpipe)") != std::string::npos);
  const auto all = rows(r.out);
  CHECK(all.size() >= 8);
  for (const Row& row : all) CHECK(row.llvmpipe == "-");
}

TEST_CASE("bench --scaling: bad options are refused with the fix") {
  Scratch s("bench-scaling-bad");
  Run tiny = pipetrace("bench --scaling --sizes 8", s);
  CHECK(tiny.code == 1);
  CHECK(tiny.err.find("--sizes: \"8\" is not an image size from 16 to 8192") != std::string::npos);
  Run junk = pipetrace("bench --scaling --sizes 64,x", s);
  CHECK(junk.code == 1);
  CHECK(junk.err.find("\"x\"") != std::string::npos);
  Run alone = pipetrace("bench --sizes 64", s);
  CHECK(alone.code == 1);
  CHECK(alone.err.find("--sizes goes with --scaling") != std::string::npos);
  Run both = pipetrace("bench --scaling " + quote(std::string(PIPETRACE_SOURCE_DIR) +
                                                  "/lessons/01-pipeline/scene.json"),
                       s);
  CHECK(both.code == 1);
  CHECK(both.err.find("not both") != std::string::npos);
  Run scene_only = pipetrace("bench --no-llvmpipe " + quote(std::string(PIPETRACE_SOURCE_DIR) +
                                                            "/lessons/01-pipeline/scene.json"),
                             s);
  CHECK(scene_only.code == 1);
  CHECK(scene_only.err.find("--no-llvmpipe goes with --scaling") != std::string::npos);
  Run none = pipetrace("bench", s);
  CHECK(none.code == 1);
  CHECK(none.err.find("--scaling") != std::string::npos);
}
