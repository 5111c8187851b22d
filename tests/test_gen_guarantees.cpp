// `pipetrace gen` (issue 16): every medium and hard scene holds what the parts it grades check,
// read off the reference's own trace of it: for clip, a corner exactly on a plane (a boundary
// value of exactly 0, E11), a polygon cut by the left plane and then the top (E13), a corner
// behind the eye (w < 0, E10); for shade's Phong part, pixels whose interpolated normal is well
// short of unit length (E22), so that a normal left unnormalised shows.
#include <doctest/doctest.h>

#include <fstream>

#include "cli_helpers.h"
#include "grade/gen.h"
#include "grade/run.h"

using namespace pt::grade;

TEST_CASE(
    "gen: every medium and hard scene has a corner on a plane, an edge cut by two planes, a corner behind the eye and short Phong normals") {
  Scratch s("gen-guarantees");
  for (Difficulty d : {Difficulty::Medium, Difficulty::Hard})
    for (uint64_t seed : {1, 2, 3, 4}) {
      CAPTURE(to_string(d));
      CAPTURE(seed);
      const std::string scene = s / "scene.json",
                        dir = s / ("trace-" + std::to_string(seed) + to_string(d));
      std::ofstream(scene) << scene_text(seed, d);
      reference_trace(scene, dir);
      const nlohmann::json clip = read_json(dir + "/04-clip.json"),
                           shade = read_json(dir + "/08-shade.json");
      bool on_plane = false, two_planes = false, behind = false;
      for (const auto& r : clip["records"]) {
        const bool clipped = r.contains("planes") && !r["planes"].empty();
        for (const auto& row : r["boundaries"])
          for (const auto& b : row) on_plane |= clipped && b.get<double>() == 0.0;
        for (const auto& c : r["clip"]) behind |= c[3].get<double>() < 0;
        bool left = false, top = false;
        if (r.contains("planes"))
          for (const auto& p : r["planes"]) {
            left |= p["plane"] == "left" && !p["crossings"].empty();
            top |= p["plane"] == "top" && !p["crossings"].empty();
          }
        two_planes |= left && top;
      }
      double shortest = 1;
      for (const auto& f : shade["window_fragments"])
        if (f.contains("reflection") && f["reflection"].contains("N_length"))
          shortest = std::min(shortest, f["reflection"]["N_length"].get<double>());
      CHECK(on_plane);
      CHECK(two_planes);
      CHECK(behind);
      // An icosahedron's normals are 63 degrees apart: half-way between two, |N| = cos(31.7 deg) =
      // 0.85.
      CHECK(shortest < 0.9);
    }
}
