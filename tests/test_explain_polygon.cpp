// pipetrace explain --polygon: a polygon's path as a chain of verdicts, on scenes built to plant
// each way of not being drawn (a face turned away, a polygon behind the eye, a sliver between
// pixel centres, a polygon behind another), every number worked out by hand from the equations.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "cli_helpers.h"
#include "two_squares.h"

using nlohmann::json;

namespace {

// One camera for all: eye at the origin looking down +z (eye space = world space), D = 1,
// F = 10, h = 1, a 20 x 20 image. E10: x = xe, y = ye, z = (10 ze - 10) / 9, w = ze; E14 and
// E15: pixel x = (xe / ze + 1) 10, pixel y = (1 - ye / ze) 10.
std::string scene(const std::string& objects) {
  return R"({"pipetrace": 1, "image": {"width": 20, "height": 20},
    "camera": {"eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1},
    "shading": "none", "objects": [)" +
         objects + "]}";
}

json explain(const std::string& scene_json, int polygon, const std::string& name) {
  Scratch s(name);
  std::ofstream(s / "scene.json") << scene_json;
  REQUIRE(
      pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t") + " --no-pictures", s)
          .code == 0);
  const Run r = pipetrace(
      "explain " + quote(s / "t") + " --polygon " + std::to_string(polygon) + " --json", s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const Run text =
      pipetrace("explain " + quote(s / "t") + " --polygon " + std::to_string(polygon), s);
  const json j = json::parse(r.out);
  CHECK(text.out.rfind(j["verdict"].get<std::string>(), 0) == 0);  // the text's first line
  return j;
}

const json& step(const json& j, const std::string& stage) {
  for (const json& s : j["steps"])
    if (s["stage"] == stage) return s;
  FAIL("no step " << stage);
  static const json none;
  return none;
}

bool has_step(const json& j, const std::string& stage) {
  for (const json& s : j["steps"])
    if (s["stage"] == stage) return true;
  return false;
}

}  // namespace

TEST_CASE("explain --polygon: a face turned away is culled, with Np, V and Np . V (E9)") {
  // Face 1 is (0,1,5) -> (-1,-1,5) -> (1,-1,5): Np = (P1 - P0) x (P2 - P0)
  // = (-1,-2,0) x (1,-2,0) = (0, 0, 4); V = eye - P0 = (0, -1, -5); Np . V = -20 <= 0: culled.
  const json j = explain(scene(R"({"vertices": [[0, 1, 5], [1, -1, 5], [-1, -1, 5]],
                                   "faces": [[0, 1, 2], [0, 2, 1]]})"),
                         1, "explain-poly-culled");
  CHECK(j["verdict"].get<std::string>().rfind(
            "polygon 1 is not drawn: it faces away (Np . V = -20 <= 0, E9)", 0) == 0);
  const json& c = step(j, "cull");
  CHECK(c["verdict"] == "culled");
  CHECK(c["Np"] == json::parse("[0, 0, 4]"));
  CHECK(c["V"] == json::parse("[0, -1, -5]"));
  CHECK(c["Np_dot_V"] == -20);
  CHECK_FALSE(has_step(j, "clip"));  // the chain stops where the polygon does
}

TEST_CASE(
    "explain --polygon: a triangle behind the eye is rejected by its planes, with the boundary values (E12)") {
  // Polygon 1 at ze = -2 (culling off): w = -2, z = (10 (-2) - 10) / 9 = -30/9 at every vertex.
  // Boundary values (E11) of (0,1,-2), (1,-1,-2), (-1,-1,-2): left w + x = -2, -1, -3; right
  // w - x = -2, -3, -1; bottom w + y = -1, -3, -3; top w - y = -3, -1, -1; near z = -30/9 each;
  // far w - z = 4/3 each. Every vertex is outside left, right, bottom, top and near. Polygon 0,
  // in front, keeps the object's box across the view volume, so E12 judges polygon by polygon.
  const json j = explain(scene(R"({"cull": false,
      "vertices": [[0, 1, 5], [1, -1, 5], [-1, -1, 5], [0, 1, -2], [1, -1, -2], [-1, -1, -2]],
      "faces": [[0, 1, 2], [3, 4, 5]]})"),
                         1, "explain-poly-behind");
  const json& k = step(j, "clip");
  CHECK(k["verdict"] == "reject");
  CHECK(k["eq"] == "E12");
  CHECK(k["outside"] == json::parse(R"(["left", "right", "bottom", "top", "near"])"));
  const json& b = k["boundary_values"];
  CHECK(b["left"] == json::parse("[-2, -1, -3]"));
  CHECK(b["top"] == json::parse("[-3, -1, -1]"));
  for (const json& v : b["near"]) CHECK(v.get<double>() == doctest::Approx(-30.0 / 9));
  CHECK_FALSE(b.contains("far"));
  CHECK(
      j["verdict"].get<std::string>().rfind(
          R"(polygon 1 is not drawn: every vertex is outside the ["left","right","bottom","top","near"] plane)",
          0) == 0);
}

TEST_CASE(
    "explain --polygon: a sliver between two rows of centres covers none, and says how near it came (E17)") {
  // At ze = 2: pixel x = 5 xe + 10, pixel y = 10 - 5 ye. Corners (-1,-0.12), (1,-0.12), (0,-0.18)
  // land on (5, 10.6), (15, 10.6), (10, 10.9): between the centres of rows 10 (y = 10.5) and
  // 11 (y = 11.5). Snapped to 1/256 pixel, 10.6 is 2714/256 = 10.6015625: the nearest centres
  // are row 10's, 10.6015625 - 10.5 = 0.1015625 above the top edge, the first of them pixel 5.
  const json j = explain(scene(R"({"cull": false,
      "vertices": [[-1, -0.12, 2], [1, -0.12, 2], [0, -0.18, 2]], "faces": [[0, 1, 2]]})"),
                         0, "explain-poly-sliver");
  const json& r = step(j, "raster");
  CHECK(r["pixels"] == 0);
  const json& n = r["nearest_centre"];
  CHECK(n["pixel"] == json::parse("[5, 10]"));
  CHECK(n["centre"] == json::parse("[5.5, 10.5]"));
  CHECK(n["distance"].get<double>() == doctest::Approx(0.1015625).epsilon(1e-12));
  CHECK(n["edge"] == json::parse("[[5, 10.6015625], [15, 10.6015625]]"));
  CHECK(j["verdict"].get<std::string>().rfind(
            "polygon 0 is drawn but covers no pixel centre (E17): the nearest, (5.5, 10.5)", 0) ==
        0);
}

TEST_CASE(
    "explain --polygon: a square behind another loses the depth test where they overlap, to it (E19)") {
  // kTwoSquares: the near square (polygon 0, ze = 3, x, y = +-1) covers pixels 7..12 by 7..12
  // (36, E15 puts its sides at 6.67 and 13.33); the far one (polygon 1, ze = 5, +-2) covers
  // pixels 6..13 by 6..13 (64, sides at 6 and 14), drawn second. Its 36 fragments inside the
  // near square lose E19 to polygon 0 (zs = 10 (1 - 1/5) / 9 = 0.889 > 10 (1 - 1/3) / 9 =
  // 0.741); the other 28 are kept and show.
  const json far = explain(kTwoSquares, 1, "explain-poly-far");
  const json& d = step(far, "depth");
  CHECK(d["fragments"] == 64);
  CHECK(d["kept"] == 28);
  CHECK(d["rejected"] == 36);
  CHECK(d["lost_to"] == json::parse(R"([{"polygon": 0, "fragments": 36}])"));
  CHECK(d["pixels_shown"] == 28);
  CHECK(far["verdict"] ==
        "polygon 1 shows at 28 of the 64 pixel centres it covers; 36 fragments lose the depth "
        "test (E19) to polygon 0 (36)");
  const json near = explain(kTwoSquares, 0, "explain-poly-near");
  CHECK(step(near, "depth")["pixels_shown"] == 36);
  CHECK(step(near, "clip")["verdict"] == "accept");
  CHECK(near["verdict"] == "polygon 0 shows at 36 of the 36 pixel centres it covers");
}

TEST_CASE(
    "explain --polygon: a polygon the scene does not have, or a missing folder, is a clear error") {
  Scratch s("explain-poly-errors");
  std::ofstream(s / "scene.json") << kTwoSquares;
  REQUIRE(
      pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t") + " --no-pictures", s)
          .code == 0);
  Run r = pipetrace("explain " + quote(s / "t") + " --polygon 2", s);
  CHECK(r.code != 0);
  CHECK(r.err.find("no polygon 2 in this trace (the scene has 2 polygons, 0 to 1)") !=
        std::string::npos);
  r = pipetrace("explain " + quote(s / "missing") + " --polygon 0", s);
  CHECK(r.code != 0);
  CHECK(r.err.find(s / "missing") != std::string::npos);
  r = pipetrace("explain " + quote(s / "t"), s);
  CHECK(r.code != 0);
  CHECK(r.err.find("--polygon") != std::string::npos);
}
