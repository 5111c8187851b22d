// bench --scaling's llvmpipe comparator (pipetrace-llvmpipe, issue 17): it covers the pixels the
// bench sphere must cover, worked out by hand, and the same count as pipetrace within the
// tolerance of frame/covered.cpp; a bad command line is refused with exit code 2.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "cli_helpers.h"
#include "frame/covered.h"
#include "run/pipeline.h"
#include "scene/bench_sphere.h"
#include "scene/sphere.h"

namespace {

const std::string kLlvmpipe = PIPETRACE_LLVMPIPE_BINARY;
// Built without OSMesa: these cases are reported skipped, never passed (tools/deps installs it).
const bool kNotBuilt = kLlvmpipe.empty();

// The nearest any face plane of the icosphere comes to its centre: the sphere of that radius
// lies inside the polyhedron, as the polyhedron lies inside the unit sphere it is inscribed in.
double inner_radius(const pt::TriMesh& m) {
  double r = 1;
  for (size_t t = 0; t < m.triangles(); ++t) {
    const glm::dvec3 a = m.vertices[m.corners[3 * t]], b = m.vertices[m.corners[3 * t + 1]],
                     c = m.vertices[m.corners[3 * t + 2]];
    r = std::min(r, std::abs(glm::dot(glm::normalize(glm::cross(b - a, c - a)), a)));
  }
  return r;
}

// A sphere of radius rho, its centre 3 in front of the eye, is seen under a cone of half-angle
// asin(rho / 3): on the view plane (D = 1) a disc of radius tan(asin(rho / 3)), which is
// tan(...) / h of the half-height, h = 0.5: in pixels, tan(...) / 0.5 * size / 2.
double disc_pixels(double rho, int size) { return std::tan(std::asin(rho / 3)) / 0.5 * size / 2; }

}  // namespace

TEST_CASE("bench llvmpipe: the comparator covers the sphere's disc, as pipetrace does" *
          doctest::skip(kNotBuilt)) {
  Scratch s("bench-llvmpipe");
  const Run r = run_binary(kLlvmpipe, "--frequency 7 --cull on --size 256 --runs 1", s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["renderer"].get<std::string>().find("llvmpipe") != std::string::npos);
  CHECK(j["triangles"] == 980);
  CHECK(j["runs"] == 1);
  CHECK(j["ms"]["low"] <= j["ms"]["median"]);
  CHECK(j["ms"]["median"] <= j["ms"]["high"]);
  const long llvm = j["covered_pixels"];
  // The unit sphere's outline: 1/sqrt(8) / 0.5 * 128 = 90.51 pixels in radius. The icosphere's
  // outline lies between that disc and the one of its inner sphere (the nearest face plane,
  // from the mesh). A disc of radius R holds between pi (R - sqrt(2)/2)^2 and pi (R + sqrt(2)/2)^2
  // pixel centres (each pixel's square lies within sqrt(2)/2 of its centre).
  const double outer = disc_pixels(1, 256),
               inner = disc_pixels(inner_radius(pt::icosphere(1, 7)), 256);
  CHECK(outer == doctest::Approx(90.51).epsilon(1e-4));
  CAPTURE(inner);
  CHECK(llvm >= M_PI * std::pow(inner - M_SQRT1_2, 2));
  CHECK(llvm <= M_PI * std::pow(outer + M_SQRT1_2, 2));
  // pipetrace on the same scene (depth-tested, as bench --scaling draws it).
  const pt::Scene scene = pt::bench_sphere_scene(7, true, 256);
  pt::Plan plan = pt::make_plan(scene);
  plan.depth_test = true;
  pt::Recorder off;
  const pt::Coverage ours = pt::coverage(pt::run_pipeline(scene, plan, off).frame);
  CAPTURE(ours.covered);
  CAPTURE(ours.rim);
  CHECK(pt::coverage_agrees(ours, llvm));
}

TEST_CASE("bench llvmpipe: a bad command line is refused with exit code 2 and the usage" *
          doctest::skip(kNotBuilt)) {
  Scratch s("bench-llvmpipe-bad");
  for (const char* args :
       {"--frequency 0 --cull on --size 256 --runs 1",
        "--frequency 7 --cull maybe --size 256 --runs 1", "--frequency 7 --cull on --size 256",
        "--frequency 7 --cull on --size 256 --runs 1 --size 64",
        "--frequency 7 --cull on --size 8 --runs 1 "}) {
    CAPTURE(args);
    const Run r = run_binary(kLlvmpipe, args, s);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("usage: pipetrace-llvmpipe --frequency F --cull on|off --size N --runs R") !=
          std::string::npos);
  }
  const Run r = run_binary(kLlvmpipe, "--frequency 7 --cull maybe --size 256 --runs 1", s);
  CHECK(r.err.find("--cull: \"maybe\" is not on or off") != std::string::npos);
}
