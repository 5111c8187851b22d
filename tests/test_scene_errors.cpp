// Scene input errors: every bad input is refused with an InputError whose message names the
// file, the JSON path of the offending value and what was expected. Also: good OBJ meshes load.
//
// The expected paths and limits below are worked out from the input each test writes and from
// the scene format (scene.h: 16384 per side, 2^26 = 67108864 pixels), never from program output.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include "scene/load.h"
#include "scene/scene.h"

namespace fs = std::filesystem;
using pt::ojson;

namespace {

const std::string kScenes = std::string(PIPETRACE_SOURCE_DIR) + "/tests/scenes";

// A small valid scene: one front-facing quad in front of a camera at the origin.
ojson base_scene() {
  return ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 32, "height": 24 },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "objects": [
      { "name": "quad",
        "vertices": [[-1, -1, 5], [-1, 1, 5], [1, 1, 5], [1, -1, 5]],
        "faces": [[0, 1, 2, 3]] }
    ]
  })");
}

std::string with(const std::function<void(ojson&)>& edit) {
  ojson j = base_scene();
  edit(j);
  return j.dump();
}

// The message of the InputError the text raises, or a marker that makes every check fail.
std::string error_of(const std::string& text, const std::string& dir = kScenes) {
  try {
    pt::parse_scene(text, "bad.json", dir);
  } catch (const pt::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not an InputError: ") + e.what() + ">";
  }
  return "<no error>";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The text must be refused, and the message must contain every part.
void expect_error(const std::string& text, const std::vector<std::string>& parts,
                  const std::string& dir = kScenes) {
  const std::string msg = error_of(text, dir);
  INFO("message: " << msg);
  CHECK_FALSE(has(msg, "<no error>"));
  CHECK_FALSE(has(msg, "<not an InputError"));
  for (const std::string& p : parts)
    CHECK_MESSAGE(has(msg, p), "the message lacks \"" << p << "\"");
}

ojson cube_vertices() {
  return ojson::parse("[[-1,-1,4],[1,-1,4],[1,1,4],[-1,1,4],[-1,-1,6],[1,-1,6],[1,1,6],[-1,1,6]]");
}

// A scratch folder of our own for files made at test time.
fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() /
               ("pipetrace-scene-errors-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST_CASE("scene errors: the base scene used by these tests is valid") {
  pt::Scene s = pt::parse_scene(base_scene().dump(), "good.json", kScenes);
  CHECK(s.objects.size() == 1);
  CHECK(s.polygon_count() == 1);
  CHECK(s.width == 32);
  CHECK(s.height == 24);
}

TEST_CASE("scene errors: malformed JSON names the file, the line and the column") {
  // Line 3 is `  "objects": [ }`: two spaces, "objects" (cols 3-11), ':' 12, ' ' 13, '[' 14,
  // ' ' 15, and the offending '}' at column 16.
  const std::string text = "{\n  \"pipetrace\": 1,\n  \"objects\": [ }\n}\n";
  expect_error(text, {"bad.json", "malformed JSON", "line 3", "column 16"});
}

TEST_CASE("scene errors: trailing garbage after the document is refused") {
  // The document ends on line 1; a second document starts at line 2, column 1.
  const std::string text = base_scene().dump() + "\n{\"x\": 1}";
  expect_error(text, {"bad.json", "malformed JSON", "line 2", "column 1", "end of input"});
  // Without the garbage the same document is fine.
  CHECK_NOTHROW(pt::parse_scene(base_scene().dump() + "\n  \n", "bad.json", kScenes));
}

TEST_CASE("scene errors: wrong types name the path and the expected type") {
  SUBCASE("a string where a number goes") {
    expect_error(with([](ojson& j) { j["camera"]["D"] = "1"; }),
                 {"bad.json", "camera.D", "expected a number", "string"});
  }
  SUBCASE("a string as a rotation angle") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["transform"] = ojson::parse(R"([{"rotate_x": "ten"}])");
                 }),
                 {"bad.json", "objects[0].transform[0].rotate_x", "expected a number", "string"});
  }
  SUBCASE("a number where an array goes") {
    expect_error(with([](ojson& j) { j["camera"]["eye"] = 5; }),
                 {"bad.json", "camera.eye", "3 numbers", "found 5"});
  }
  SUBCASE("an object where the object list goes") {
    expect_error(with([](ojson& j) { j["objects"] = ojson::object(); }),
                 {"bad.json", "objects", "expected an array"});
  }
  SUBCASE("a number where the face list goes") {
    expect_error(with([](ojson& j) { j["objects"][0]["faces"] = 3; }),
                 {"bad.json", "objects[0].faces", "expected an array"});
  }
  SUBCASE("a number where true/false goes") {
    expect_error(with([](ojson& j) { j["objects"][0]["cull"] = 1; }),
                 {"bad.json", "objects[0].cull", "true or false"});
  }
}

TEST_CASE("scene errors: a vec3 of 2 numbers") {
  expect_error(with([](ojson& j) { j["objects"][0]["vertices"][1] = ojson::parse("[-1, 1]"); }),
               {"bad.json", "objects[0].vertices[1]", "3 numbers"});
  expect_error(with([](ojson& j) { j["camera"]["target"] = ojson::parse("[0, 1]"); }),
               {"bad.json", "camera.target", "3 numbers"});
}

TEST_CASE("scene errors: an unknown key is named, with a suggestion for a typo") {
  SUBCASE("rotat_y in a transform step") {
    expect_error(
        with([](ojson& j) { j["objects"][0]["transform"] = ojson::parse(R"([{"rotat_y": 30}])"); }),
        {"bad.json", "objects[0].transform[0]", "\"rotat_y\"", "did you mean \"rotate_y\"?"});
  }
  SUBCASE("colr in a material") {
    std::string msg = error_of(with(
        [](ojson& j) { j["objects"][0]["material"] = ojson::parse(R"({"colr": [1, 0, 0]})"); }));
    INFO("message: " << msg);
    CHECK(has(msg, "bad.json"));
    CHECK(has(msg, "objects[0].material"));
    CHECK(has(msg, "\"colr\""));
    // "color" and "colour" are both accepted spellings; either is the right suggestion.
    CHECK((has(msg, "did you mean \"color\"?") || has(msg, "did you mean \"colour\"?")));
  }
  SUBCASE("camra at the top level") {
    expect_error(with([](ojson& j) { j["camra"] = j["camera"]; }),
                 {"bad.json", "\"camra\"", "did you mean \"camera\"?"});
  }
  SUBCASE("a key nothing like any accepted one lists the accepted keys") {
    expect_error(with([](ojson& j) { j["camera"]["field_of_view"] = 60; }),
                 {"bad.json", "camera", "\"field_of_view\"", "accepted keys", "eye", "target"});
  }
}

TEST_CASE("scene errors: the format version") {
  SUBCASE("missing \"pipetrace\"") {
    expect_error(with([](ojson& j) { j.erase("pipetrace"); }),
                 {"bad.json", "missing \"pipetrace\""});
  }
  SUBCASE("pipetrace: 2") {
    expect_error(with([](ojson& j) { j["pipetrace"] = 2; }), {"bad.json", "pipetrace", "format 1"});
  }
}

TEST_CASE("scene errors: face indices") {
  SUBCASE("not a whole number") {
    expect_error(
        with([](ojson& j) { j["objects"][0]["faces"] = ojson::parse("[[0, 1, 2.5, 3]]"); }),
        {"bad.json", "objects[0].faces[0][2]", "whole number", "2.5"});
  }
  SUBCASE("negative") {
    expect_error(with([](ojson& j) { j["objects"][0]["faces"] = ojson::parse("[[0, -1, 2, 3]]"); }),
                 {"bad.json", "objects[0].faces[0][1]", "out of range", "0 to 3"});
  }
  SUBCASE("8 for 8 vertices (indices are 0-based: 0 to 7)") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["vertices"] = cube_vertices();
                   j["objects"][0]["faces"] = ojson::parse("[[0, 3, 2, 1], [4, 5, 6, 8]]");
                 }),
                 {"bad.json", "objects[0].faces[1][3]", "8", "0 to 7"});
  }
  SUBCASE("a face of 2 indices") {
    expect_error(with([](ojson& j) { j["objects"][0]["faces"] = ojson::parse("[[0, 1]]"); }),
                 {"bad.json", "objects[0].faces[0]", "at least 3"});
  }
}

TEST_CASE("scene errors: polygons that are not convex and planar") {
  SUBCASE("a non-convex quad (a dart: corner 1 lies inside the triangle of the others)") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["vertices"] =
                       ojson::parse("[[0, 0, 5], [2, 1, 5], [4, 0, 5], [2, 3, 5]]");
                 }),
                 {"bad.json", "objects[0].faces[0]", "not convex"});
  }
  SUBCASE("a non-planar quad (one corner lifted off the plane z = 5)") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["vertices"] =
                       ojson::parse("[[-1, -1, 5], [-1, 1, 5], [1, 1, 6], [1, -1, 5]]");
                 }),
                 {"bad.json", "objects[0].faces[0]", "not planar"});
  }
  SUBCASE("a bow-tie quad (its edges 0-1 and 2-3 cross at (0.5, 0.5))") {
    // Its two lobes have opposite windings and equal areas, so its signed area is 0; it is not
    // a degenerate polygon but a self-intersecting one, and under perspective the lobes differ.
    expect_error(with([](ojson& j) {
                   j["objects"][0]["vertices"] =
                       ojson::parse("[[0, 0, 5], [1, 1, 5], [1, 0, 5], [0, 1, 5]]");
                 }),
                 {"bad.json", "objects[0].faces[0]", "not convex"});
  }
  SUBCASE("a pentagram: every corner turns the same way, but it winds twice and is not convex") {
    // Corners 0, 2, 4, 1, 3 of a regular pentagon in the plane z = 5: a five-pointed star.
    ojson v = ojson::array();
    for (int k : {0, 2, 4, 1, 3}) {
      double a = (90.0 + 72.0 * k) * std::numbers::pi / 180.0;
      v.push_back({std::cos(a), std::sin(a), 5.0});
    }
    expect_error(with([&](ojson& j) {
                   j["objects"][0]["vertices"] = v;
                   j["objects"][0]["faces"] = ojson::parse("[[0, 1, 2, 3, 4]]");
                 }),
                 {"bad.json", "objects[0].faces[0]", "not convex"});
  }
}

TEST_CASE("scene errors: the camera") {
  SUBCASE("D = 0") {
    expect_error(with([](ojson& j) { j["camera"]["D"] = 0; }), {"bad.json", "camera", "D", "> 0"});
  }
  SUBCASE("D < 0") {
    expect_error(with([](ojson& j) { j["camera"]["D"] = -1; }), {"bad.json", "camera", "D", "> 0"});
  }
  SUBCASE("F = D") {
    expect_error(with([](ojson& j) { j["camera"]["F"] = 1; }),
                 {"bad.json", "camera", "F", "greater than D"});
  }
  SUBCASE("F < D") {
    expect_error(with([](ojson& j) { j["camera"]["F"] = 0.5; }),
                 {"bad.json", "camera", "F", "greater than D"});
  }
  SUBCASE("h = 0") {
    expect_error(with([](ojson& j) { j["camera"]["h"] = 0; }), {"bad.json", "camera", "h", "> 0"});
  }
  SUBCASE("h < 0") {
    expect_error(with([](ojson& j) { j["camera"]["h"] = -0.5; }),
                 {"bad.json", "camera", "h", "> 0"});
  }
  SUBCASE("eye == target") {
    expect_error(with([](ojson& j) {
                   j["camera"]["eye"] = ojson::parse("[1, 2, 3]");
                   j["camera"]["target"] = ojson::parse("[1, 2, 3]");
                 }),
                 {"bad.json", "camera", "same point"});
  }
  SUBCASE("up parallel to the view direction") {
    expect_error(with([](ojson& j) { j["camera"]["up"] = ojson::parse("[0, 0, 3]"); }),
                 {"bad.json", "camera", "up", "parallel"});
  }
  SUBCASE("up anti-parallel to the view direction") {
    expect_error(with([](ojson& j) { j["camera"]["up"] = ojson::parse("[0, 0, -1]"); }),
                 {"bad.json", "camera", "up", "parallel"});
  }
}

TEST_CASE("scene errors: the image size") {
  SUBCASE("width 0") {
    expect_error(with([](ojson& j) { j["image"]["width"] = 0; }),
                 {"bad.json", "image.width", "out of range", "1 to 16384"});
  }
  SUBCASE("width 1.5") {
    expect_error(with([](ojson& j) { j["image"]["width"] = 1.5; }),
                 {"bad.json", "image.width", "whole number", "1.5"});
  }
  SUBCASE("width 1e9") {
    expect_error(with([](ojson& j) { j["image"]["width"] = 1e9; }),
                 {"bad.json", "image.width", "out of range", "16384"});
  }
  SUBCASE("height -3") {
    expect_error(with([](ojson& j) { j["image"]["height"] = -3; }),
                 {"bad.json", "image.height", "out of range"});
  }
  SUBCASE("100000 x 100000") {
    expect_error(with([](ojson& j) {
                   j["image"]["width"] = 100000;
                   j["image"]["height"] = 100000;
                 }),
                 {"bad.json", "image", "100000"});
  }
  SUBCASE("16384 x 8192 is within the side limit but over 2^26 = 67108864 pixels") {
    expect_error(with([](ojson& j) {
                   j["image"]["width"] = 16384;
                   j["image"]["height"] = 8192;
                 }),
                 {"bad.json", "image", "67108864"});
  }
  SUBCASE("8192 x 8193 is one row over the pixel limit") {
    expect_error(with([](ojson& j) {
                   j["image"]["width"] = 8192;
                   j["image"]["height"] = 8193;
                 }),
                 {"bad.json", "image", "67108864"});
  }
  SUBCASE("8192 x 8192 is exactly the pixel limit and accepted") {
    pt::Scene s = pt::parse_scene(with([](ojson& j) {
                                    j["image"]["width"] = 8192;
                                    j["image"]["height"] = 8192;
                                  }),
                                  "big.json", kScenes);
    CHECK(s.width == 8192);
    CHECK(s.height == 8192);
  }
}

TEST_CASE("scene errors: a number too large for a double (1e999) names the file and the key") {
  std::string text = base_scene().dump();
  const std::string from = "\"D\":1";
  REQUIRE(has(text, from));
  text.replace(text.find(from), from.size(), "\"D\":1e999");
  const std::string msg = error_of(text);
  INFO("message: " << msg);
  CHECK(has(msg, "bad.json"));
  CHECK(has(msg, "number"));
  // PITFALLS.md: nlohmann's "number overflow" does not say where; wrap it with the key.
  CHECK(has(msg, "camera.D"));
}

TEST_CASE("scene errors: a deeply nested document is refused without crashing") {
  SUBCASE("arrays 1000 deep") {
    std::string text =
        "{\"pipetrace\": 1, \"objects\": " + std::string(1000, '[') + std::string(1000, ']') + "}";
    expect_error(text, {"bad.json", "deep"});
  }
  SUBCASE("objects 1000 deep") {
    std::string text = "{\"pipetrace\": 1, \"camera\": ";
    for (int i = 0; i < 1000; ++i) text += "{\"a\": ";
    text += "0" + std::string(1000, '}') + "}";
    expect_error(text, {"bad.json", "deep"});
  }
  SUBCASE("arrays 200000 deep (would overflow the stack if anything recursed)") {
    std::string text = std::string(200000, '[') + std::string(200000, ']');
    expect_error(text, {"bad.json", "deep"});
  }
}

TEST_CASE("scene errors: mesh files") {
  auto mesh_scene = [](const std::string& mesh) {
    return with([&](ojson& j) {
      j["objects"][0].erase("vertices");
      j["objects"][0].erase("faces");
      j["objects"][0]["mesh"] = mesh;
    });
  };
  SUBCASE("a missing mesh file") {
    expect_error(mesh_scene("no-such-mesh.obj"), {"no-such-mesh.obj", "objects[0].mesh"});
  }
  SUBCASE("a mesh path that is a directory") {
    expect_error(mesh_scene("meshes"), {"meshes", "objects[0].mesh"});
  }
  SUBCASE("an empty OBJ file") {
    expect_error(mesh_scene("bad/empty.obj"), {"empty.obj", "objects[0].mesh", "no vertices"});
  }
  SUBCASE("an OBJ face naming vertex 4 of 3") {
    expect_error(mesh_scene("bad/face_past_end.obj"),
                 {"face_past_end.obj", "objects[0].mesh", "vertex 4", "3 vertices"});
  }
  SUBCASE("an OBJ vertex \"v nan 0 0\" (on line 3 of the file)") {
    expect_error(mesh_scene("bad/nan_vertex.obj"),
                 {"nan_vertex.obj", "objects[0].mesh", "line 3", "not a finite number"});
  }
  SUBCASE(
      "an OBJ face \"f 1 2\" of two corners (on line 6 of the file), which tinyobjloader drops without a word") {
    expect_error(mesh_scene("bad/two_corner_face.obj"),
                 {"two_corner_face.obj", "objects[0].mesh", "line 6", "2 corners", "at least 3"});
  }
  SUBCASE("both an inline mesh and a mesh file") {
    expect_error(with([](ojson& j) { j["objects"][0]["mesh"] = "cube.obj"; }),
                 {"bad.json", "objects[0]", "not both"});
  }
}

TEST_CASE("scene errors: an OBJ polygon of 260 corners is read whole or refused, never cut short") {
  // tinyobjloader counts a face's corners in an unsigned char: 260 corners would read as 4.
  fs::path dir = scratch("260gon");
  {
    std::ofstream obj(dir / "disc.obj");
    obj.precision(17);
    const int n = 260;
    for (int k = 0; k < n; ++k) {
      double a = 2.0 * std::numbers::pi * k / n;
      obj << "v " << std::cos(a) << " " << std::sin(a) << " 0\n";
    }
    obj << "f";
    for (int k = 1; k <= n; ++k) obj << " " << k;
    obj << "\n";
  }
  std::string text = with([](ojson& j) {
    j["objects"][0].erase("vertices");
    j["objects"][0].erase("faces");
    j["objects"][0]["mesh"] = "disc.obj";
    j["objects"][0]["transform"] = ojson::parse(R"([{"translate": [0, 0, 5]}])");
  });
  try {
    pt::Scene s = pt::parse_scene(text, "disc.json", dir.string());
    REQUIRE(s.objects.size() == 1);
    const pt::Object& o = s.objects[0];
    CHECK(o.vertices.size() == 260);
    REQUIRE(o.face_count() == 1);
    CHECK(o.face_offsets[1] - o.face_offsets[0] == 260);
  } catch (const pt::InputError& e) {
    INFO("refused with: " << e.what());
    CHECK(has(e.what(), "disc.obj"));
  }
  fs::remove_all(dir);
}

TEST_CASE("scene errors: lights") {
  SUBCASE("an unknown light type") {
    expect_error(with([](ojson& j) { j["lights"] = ojson::parse(R"([{"type": "spot"}])"); }),
                 {"bad.json", "lights[0].type", "\"spot\"", "ambient", "point", "directional"});
  }
  SUBCASE("a point light without a position") {
    expect_error(with([](ojson& j) {
                   j["lights"] = ojson::parse(
                       R"([{"type": "ambient"}, {"type": "point", "intensity": [1, 1, 1]}])");
                 }),
                 {"bad.json", "lights[1]", "position"});
  }
  SUBCASE("a light without a type") {
    expect_error(
        with([](ojson& j) { j["lights"] = ojson::parse(R"([{"intensity": [1, 1, 1]}])"); }),
        {"bad.json", "lights[0]", "type"});
  }
}

TEST_CASE("scene errors: transforms") {
  auto step = [](const char* json) {
    return with([&](ojson& j) { j["objects"][0]["transform"] = ojson::parse(json); });
  };
  SUBCASE("scale 0") {
    expect_error(step(R"([{"scale": 0}])"),
                 {"bad.json", "objects[0].transform[0].scale", "non-zero"});
  }
  SUBCASE("scale [1, 0, 1] in the second step") {
    expect_error(step(R"([{"rotate_y": 10}, {"scale": [1, 0, 1]}])"),
                 {"bad.json", "objects[0].transform[1].scale", "non-zero"});
  }
  SUBCASE("a singular matrix (row 2 is twice row 1)") {
    expect_error(step(R"([{"matrix": [[1, 2, 3, 0], [2, 4, 6, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}])"),
                 {"bad.json", "objects[0].transform[0].matrix", "singular"});
  }
  SUBCASE("a matrix with a zero row") {
    expect_error(step(R"([{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]]}])"),
                 {"bad.json", "objects[0].transform[0].matrix", "singular"});
  }
  SUBCASE("a non-affine matrix (last row not [0, 0, 0, 1])") {
    expect_error(step(R"([{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 0]]}])"),
                 {"bad.json", "objects[0].transform[0].matrix", "[0, 0, 0, 1]"});
  }
  SUBCASE("a matrix of 3 rows") {
    expect_error(step(R"([{"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]}])"),
                 {"bad.json", "objects[0].transform[0].matrix", "4 rows"});
  }
  SUBCASE("two keys in one step") {
    expect_error(step(R"([{"rotate_y": 10, "translate": [1, 2, 3]}])"),
                 {"bad.json", "objects[0].transform[0]", "one key"});
  }
}

TEST_CASE("scene errors: points past 1e150, where the stages' products overflow") {
  SUBCASE("a vertex at 1e307, finite but its cross products not") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["vertices"][2] = {1, 1e307, 5};
                 }),
                 {"bad.json", "objects[0].vertices[2]", "1e+307 from the origin", "1e150"});
  }
  SUBCASE("a scale that carries a vertex past 1e308") {
    expect_error(with([](ojson& j) {
                   j["objects"][0]["transform"] = ojson::parse(R"([{"scale": [1, 1e300, 1]}])");
                   j["objects"][0]["vertices"][0] = {-1, -1e10, 5};
                 }),
                 {"bad.json", "objects[0].vertices[0]", "more than 1e308",
                  "smaller coordinates or factors"});
  }
  SUBCASE("the eye at 1e200") {
    expect_error(with([](ojson& j) {
                   j["camera"]["eye"] = {0, 0, -1e200};
                 }),
                 {"bad.json", "camera.eye", "1e+200", "1e150"});
  }
  SUBCASE("a point light at 1e151") {
    expect_error(with([](ojson& j) {
                   j["lights"] = ojson::parse(R"([{"type": "point", "position": [0, 1e151, 0]}])");
                 }),
                 {"bad.json", "lights[0].position", "1e+151", "1e150"});
  }
  SUBCASE("1e150 itself is taken") {
    CHECK(error_of(with([](ojson& j) {
            j["objects"][0]["vertices"][2] = {1, 1e150, 5};
          })) == "<no error>");
  }
}

TEST_CASE("scene errors: shading") {
  SUBCASE("an unknown shading names the accepted ones") {
    expect_error(with([](ojson& j) { j["shading"] = "toon"; }),
                 {"bad.json", "shading", "\"toon\"", "flat", "none", "gouraud", "phong"});
  }
  SUBCASE("an unknown shading on an object names the object") {
    expect_error(with([](ojson& j) { j["objects"][0]["shading"] = "gooraud"; }),
                 {"bad.json", "objects[0].shading", "\"gooraud\"", "gouraud"});
  }
  SUBCASE("an unknown interpolation names the accepted ones") {
    expect_error(with([](ojson& j) { j["interpolation"] = "linear"; }),
                 {"bad.json", "interpolation", "\"linear\"", "affine", "perspective"});
  }
}

TEST_CASE("scene errors: load_scene names the file it was given") {
  SUBCASE("a missing scene file") {
    const std::string path = kScenes + "/no-such-scene.json";
    try {
      pt::load_scene(path);
      FAIL("no error");
    } catch (const pt::InputError& e) {
      CHECK(has(e.what(), path));
      CHECK(has(e.what(), "no such file"));
    }
  }
  SUBCASE("a folder") {
    try {
      pt::load_scene(kScenes);
      FAIL("no error");
    } catch (const pt::InputError& e) {
      CHECK(has(e.what(), kScenes));
      CHECK(has(e.what(), "folder"));
    }
  }
  SUBCASE("a scene file with a typo") {
    const std::string path = kScenes + "/bad_typo.json";
    try {
      pt::load_scene(path);
      FAIL("no error");
    } catch (const pt::InputError& e) {
      INFO("message: " << e.what());
      CHECK(has(e.what(), path));
      CHECK(has(e.what(), "objects[0].transform[0]"));
      CHECK(has(e.what(), "did you mean \"rotate_y\"?"));
    }
  }
}

TEST_CASE("scene: OBJ meshes load relative to the scene's folder, quads kept as quads") {
  pt::Scene s = pt::load_scene(kScenes + "/mesh_ok.json");
  REQUIRE(s.objects.size() == 2);

  // cube.obj: 8 "v" lines and 6 "f" lines of 4 corners each; OBJ indices are 1-based.
  const pt::Object& cube = s.objects[0];
  CHECK(cube.name == "cube");
  REQUIRE(cube.vertices.size() == 8);
  REQUIRE(cube.face_count() == 6);
  for (size_t f = 0; f < 6; ++f) CHECK(cube.face_offsets[f + 1] - cube.face_offsets[f] == 4);
  CHECK(cube.corners.size() == 24);
  CHECK(cube.vertices[0] == pt::dvec3(-1, -1, -1));
  CHECK(cube.vertices[6] == pt::dvec3(1, 1, 1));
  // "f 1//1 4//1 3//1 2//1" and "f 1 5 8 4", minus one.
  CHECK(std::vector<uint32_t>(cube.corners.begin(), cube.corners.begin() + 4) ==
        std::vector<uint32_t>{0, 3, 2, 1});
  CHECK(std::vector<uint32_t>(cube.corners.begin() + 8, cube.corners.begin() + 12) ==
        std::vector<uint32_t>{0, 4, 7, 3});
  CHECK(cube.front_ccw);  // from the scene's "front_face": "ccw"

  // meshes/pyramid.obj, in a sub-folder: 5 vertices, a quad base then 4 triangles, in two groups.
  const pt::Object& pyr = s.objects[1];
  CHECK(pyr.name == "pyramid");
  REQUIRE(pyr.vertices.size() == 5);
  REQUIRE(pyr.face_count() == 5);
  std::vector<uint32_t> sizes;
  for (size_t f = 0; f < 5; ++f) sizes.push_back(pyr.face_offsets[f + 1] - pyr.face_offsets[f]);
  CHECK(sizes == std::vector<uint32_t>{4, 3, 3, 3, 3});
  CHECK(std::vector<uint32_t>(pyr.corners.begin(), pyr.corners.begin() + 4) ==
        std::vector<uint32_t>{0, 1, 2, 3});
  CHECK(std::vector<uint32_t>(pyr.corners.end() - 3, pyr.corners.end()) ==
        std::vector<uint32_t>{3, 4, 0});
  CHECK(pyr.vertices[4] == pt::dvec3(0, 2, 0));
  CHECK(s.polygon_count() == 11);
}
