// pipetrace explain: a pixel's history read back from a windowed trace.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "cli_helpers.h"
#include "two_squares.h"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// E14: zs = F (1 - D / ze) / (F - D).
double zs(double ze) { return 10.0 * (1.0 - 1.0 / ze) / 9.0; }

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace

TEST_CASE(
    "explain: a pixel in the overlap of two squares lists both fragments, the far one failing the depth test") {
  Scratch s("explain-overlap");
  write_file(s / "scene.json", kTwoSquares);
  // Pixel (10, 10): centre (10.5, 10.5) is 0.5 px right of and below the image centre; the near
  // square spans xs = D xe / (a h ze) in [-1/3, 1/3], px = (xs + 1) / 2 * 20 in [20/3, 40/3] =
  // [6.67, 13.33], so it covers it.
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t") +
                        " --window 9,9,12,12 --no-pictures",
                    s)
              .code == 0);
  const Run r = pipetrace("explain " + quote(s / "t") + " --pixel 10,10 --json", s);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const json h = json::parse(r.out);
  CHECK(h["pixel"] == json({10, 10}));
  REQUIRE(h["spans"].size() == 2);
  CHECK(h["spans"][0]["polygon"] == 0);
  CHECK(h["spans"][1]["polygon"] == 1);
  // Near square: x from 20/3 to 40/3, up to the 1/256-pixel snap (E17).
  CHECK(h["spans"][0]["xstart"].get<double>() == doctest::Approx(20.0 / 3).epsilon(1e-3));
  CHECK(h["spans"][0]["xend"].get<double>() == doctest::Approx(40.0 / 3).epsilon(1e-3));

  const json& f = h["fragments"];
  REQUIRE(f.size() == 2);
  CHECK(f[0]["polygon"] == 0);
  CHECK(f[0]["z"].get<double>() == doctest::Approx(float(zs(3))));
  CHECK(f[0]["Z_before"].get<double>() == 1.0);  // the cleared buffer (E19)
  CHECK(f[0]["kept"] == true);
  CHECK(f[1]["polygon"] == 1);
  CHECK(f[1]["z"].get<double>() == doctest::Approx(float(zs(5))));
  // what the near square left
  CHECK(f[1]["Z_before"].get<double>() == doctest::Approx(float(zs(3))));
  CHECK(f[1]["kept"] == false);
  // Shading: unlit, the material colour as it is; only the near one is shown.
  CHECK(f[0]["shade"]["visible"] == true);
  CHECK(f[1]["shade"]["visible"] == false);
  CHECK(f[0]["shade"]["colour"][0].get<double>() == doctest::Approx(0.8));
  CHECK(f[1]["shade"]["colour"][2].get<double>() == doctest::Approx(0.8));
  CHECK(f[0]["object"]["name"] == "near <b>red</b>");
  CHECK(h["final"]["polygon"] == 0);
  CHECK(h["final"]["depth"].get<double>() == doctest::Approx(float(zs(3))));

  const Run text = pipetrace("explain " + quote(s / "t") + " --pixel 10,10", s);
  REQUIRE(text.code == 0);
  CHECK(text.out.find("kept") != std::string::npos);
  CHECK(text.out.find("rejected") != std::string::npos);
  CHECK(text.out.find("final: colour [0.8, 0.1, 0.1] from polygon 0") != std::string::npos);
}

TEST_CASE("explain: a pixel outside both squares shows the background") {
  Scratch s("explain-background");
  write_file(s / "scene.json", kTwoSquares);
  // Pixel (0, 0): the far square spans xs in [-0.4, 0.4], pixels 6 .. 14: (0, 0) is uncovered.
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t") +
                        " --window 0,0,2,2 --no-pictures",
                    s)
              .code == 0);
  const Run r = pipetrace("explain " + quote(s / "t") + " --pixel 0,0 --json", s);
  REQUIRE(r.code == 0);
  const json h = json::parse(r.out);
  CHECK(h["spans"].empty());
  CHECK(h["fragments"].empty());
  CHECK(h["final"]["colour"] == "background");
}

// At ze = 2 (E10, E14, E15 with D = 1, h = 1, 20 x 20): pixel x = 5 xe + 10, pixel y = 10 - 5 ye.
std::string flat_scene(const std::string& objects) {
  return R"({"pipetrace": 1, "image": {"width": 20, "height": 20},
    "camera": {"eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1},
    "shading": "none", "objects": [)" +
         objects + "]}";
}

json explain_untraced_pixel(const std::string& scene, int i, int j, const std::string& name,
                            std::string* text = nullptr) {
  Scratch s(name);
  write_file(s / "scene.json", scene);
  REQUIRE(
      pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "t") + " --no-pictures", s)
          .code == 0);
  const std::string where = std::to_string(i) + "," + std::to_string(j);
  const Run r = pipetrace("explain " + quote(s / "t") + " --pixel " + where + " --json", s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const json h = json::parse(r.out);
  const Run t = pipetrace("explain " + quote(s / "t") + " --pixel " + where, s);
  CHECK(t.out.rfind(h["verdict"].get<std::string>(), 0) == 0);  // the text's first line
  if (text) *text = t.out;
  return h;
}

TEST_CASE("explain --pixel without a window: the overlap of two squares, replayed from the spans") {
  // The windowed test above, traced without --window: the same two fragments, by the replay of
  // E18 and E19 over every span (the near square's z = zs(3), then the far one's zs(5) >= it).
  std::string text;
  const json h = explain_untraced_pixel(kTwoSquares, 10, 10, "explain-replay-overlap", &text);
  CHECK(h.contains("replayed"));
  const json& f = h["fragments"];
  REQUIRE(f.size() == 2);
  CHECK(f[0]["polygon"] == 0);
  CHECK(f[0]["z"].get<double>() == double(float(zs(3))));
  CHECK(f[0]["Z_before"].get<double>() == 1.0);
  CHECK(f[0]["kept"] == true);
  CHECK(f[1]["polygon"] == 1);
  CHECK(f[1]["z"].get<double>() == double(float(zs(5))));
  CHECK(f[1]["Z_before"].get<double>() == double(float(zs(3))));
  CHECK(f[1]["kept"] == false);
  CHECK(f[1]["object"]["name"] == "far blue");
  CHECK(h["final"] == json({{"polygon", 0}, {"depth", double(float(zs(3)))}}));
  // zs(5) - zs(3) = 10 (1/3 - 1/5) / 9 = 4/27 = 0.148148, up to the float z-buffer's rounding.
  char by[32];
  std::snprintf(by, sizeof by, "%.6g", double(float(zs(5))) - double(float(zs(3))));
  CHECK(std::string(by) == "0.148148");
  CHECK(h["verdict"] ==
        "pixel (10, 10) shows polygon 0, its fragment kept by the depth test at z = 0.740741 "
        "(E19); lost the depth test there: polygon 1 (z = 0.888889 >= Z = 0.740741, farther by "
        "0.148148)");
  CHECK(text.find("final: polygon 0, depth 0.740741") != std::string::npos);
}

TEST_CASE(
    "explain --pixel without a window: on a shared edge the centre on xend is outside the left square, inside the right (E17)") {
  // Two squares side by side at ze = 2, ye in [-0.5, 0.5] (rows 7.5 to 12.5): the left one
  // xe in [-0.5, 0.5], pixels x 7.5 to 12.5; the right one xe in [0.5, 1.5], x 12.5 to 17.5.
  // Pixel 12's centre, x = 12.5, is the left square's xend and the right one's xstart: E17
  // (xstart <= x < xend) gives it to the right one only. Its z: zs(2) = 10 (1 - 1/2) / 9 = 5/9.
  const std::string squares = flat_scene(R"({"cull": false,
      "vertices": [[-0.5, -0.5, 2], [-0.5, 0.5, 2], [0.5, 0.5, 2], [0.5, -0.5, 2], [1.5, 0.5, 2],
                   [1.5, -0.5, 2]],
      "faces": [[0, 1, 2, 3], [3, 2, 4, 5]]})");
  const json h = explain_untraced_pixel(squares, 12, 10, "explain-replay-edge");
  REQUIRE(h["spans"].size() == 1);
  CHECK(h["spans"][0]["polygon"] == 1);
  CHECK(h["spans"][0]["xstart"] == 12.5);
  REQUIRE(h["fragments"].size() == 1);  // drawn exactly once
  CHECK(h["fragments"][0]["polygon"] == 1);
  CHECK(h["fragments"][0]["z"].get<double>() == double(float(5.0 / 9)));
  REQUIRE(h["near"].size() == 1);
  const json& n = h["near"][0];
  CHECK(n["polygon"] == 0);
  CHECK(n["distance"] == 0.0);
  CHECK(n["xend"] == 12.5);
  CHECK(n["why"] ==
        "its span on row 10 ends at xend = 12.5, and a centre on xend is outside (E17: covered "
        "iff xstart <= x < xend)");
  CHECK(h["final"]["polygon"] == 1);

  // Pixel 6, one left of the left square: its centre 6.5 is 1 pixel before xstart = 7.5.
  const json left = explain_untraced_pixel(squares, 6, 10, "explain-replay-left");
  CHECK(left["fragments"].empty());
  REQUIRE(left["near"].size() == 1);
  CHECK(left["near"][0]["distance"] == 1.0);
  CHECK(left["verdict"] ==
        "pixel (6, 10) shows the background: no span covers its centre (6.5, 10.5) (E17); "
        "nearest, polygon 0: its span on row 10 starts at xstart = 7.5, right of the centre x = "
        "6.5 (E17: covered iff xstart <= x < xend)");
}

TEST_CASE(
    "explain --pixel without a window: a sliver between two rows of centres passes near one and covers none (E17)") {
  // test_explain_polygon's sliver: its top edge at y = 10.6015625 once snapped to 1/256 pixel,
  // from x = 5 to 15; pixel (5, 10)'s centre (5.5, 10.5) is 0.1015625 above it, and no span of
  // row 10 is the sliver's.
  const json h = explain_untraced_pixel(flat_scene(R"({"cull": false,
      "vertices": [[-1, -0.12, 2], [1, -0.12, 2], [0, -0.18, 2]], "faces": [[0, 1, 2]]})"),
                                        5, 10, "explain-replay-sliver");
  CHECK(h["spans"].empty());
  CHECK(h["fragments"].empty());
  REQUIRE(h["near"].size() == 1);
  const json& n = h["near"][0];
  CHECK(n["polygon"] == 0);
  CHECK(n["distance"].get<double>() == doctest::Approx(0.1015625).epsilon(1e-12));
  CHECK(n["edge"] == json::parse("[[5, 10.6015625], [15, 10.6015625]]"));
  CHECK(h["final"]["colour"] == "background");
  CHECK(h["verdict"].get<std::string>().rfind(
            "pixel (5, 10) shows the background: no span covers its centre (5.5, 10.5) (E17); "
            "nearest, polygon 0: it covers no pixel centre on row 10; its edge from (5, 10.6016) "
            "to (15, 10.6016) passes 0.101562 pixels from the centre",
            0) == 0);
}

TEST_CASE("explain: clear errors, never a crash") {
  Scratch s("explain-errors");
  write_file(s / "scene.json", kTwoSquares);
  REQUIRE(
      pipetrace(
          "trace " + quote(s / "scene.json") + " -o " + quote(s / "nowindow") + " --no-pictures", s)
          .code == 0);
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "w") +
                        " --window 9,9,12,12 --no-pictures",
                    s)
              .code == 0);
  auto fails_with = [&](const std::string& args, std::initializer_list<const char*> parts) {
    const Run r = pipetrace("explain " + args, s);
    INFO("explain " << args << " -> " << r.code << ": " << r.err);
    CHECK(r.code == 1);
    for (const char* p : parts) CHECK(r.err.find(p) != std::string::npos);
  };
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "one") +
                        " --polygons 0 --no-pictures",
                    s)
              .code == 0);
  // One case, not SUBCASEs: doctest would re-run the two traces above for every subcase.
  // without a window, a trace of some polygons cannot be replayed: it says how to make one
  fails_with(quote(s / "one") + " --pixel 10,10",
             {"no pixel window", "--polygons", "--window 10,10,11,11"});
  // a trace of some stages only: the pixel's fragments, and the stages it lacks named
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "some") +
                        " --stages depth,shade --window 9,9,12,12 --no-pictures",
                    s)
              .code == 0);
  {
    const Run r = pipetrace("explain " + quote(s / "some") + " --pixel 10,10 --json", s);
    REQUIRE_MESSAGE(r.code == 0, r.err);
    const json h = json::parse(r.out);
    CHECK(h["not_traced"] == json::parse(R"(["raster"])"));
    CHECK(h["fragments"].size() == 2);
  }
  // a trace file that is a link (here to a device that never ends) is refused, not read
  fs::copy(s / "w", s / "linked", fs::copy_options::recursive);
  fs::remove(s / "linked/06-raster.json");
  fs::create_symlink("/dev/zero", s / "linked/06-raster.json");
  fails_with(quote(s / "linked") + " --pixel 10,10", {"06-raster.json", "not a regular file"});
  // a depth record the replay does not reproduce (an edited trace) is not explained from
  {
    json depth = json::parse(std::ifstream(s / "nowindow/07-depth.json"));
    depth["records"][0]["kept"] = 3;
    write_file(s / "nowindow/07-depth.json", depth.dump());
  }
  fails_with(
      quote(s / "nowindow") + " --pixel 10,10",
      {"does not give polygon 0 the fragments its depth record counts", "--window 10,10,11,11"});
  // a pixel outside the window, outside the image, a missing folder, a malformed pixel
  fails_with(quote(s / "w") + " --pixel 1,1", {"outside the trace's window", "--window 1,1,2,2"});
  fails_with(quote(s / "w") + " --pixel 20,3", {"outside the 20 x 20 image"});
  fails_with(quote(s / "nope") + " --pixel 1,1", {"nope", "no such trace folder"});
  fails_with(quote(s / "w") + " --pixel 1", {"--pixel", "I,J"});
  // a trace file of the wrong shape (hostile or broken): scanline as a string, a record not an
  // object
  write_file(s / "w/06-raster.json",
             R"({"records": [{"scanline": "ten", "first": 0, "last": 30}, 7]})");
  fails_with(quote(s / "w") + " --pixel 10,10",
             {"w", "does not have the shape", "trace the scene again"});
  // a manifest that is not JSON
  write_file(s / "w/trace.json", "{ not json");
  fails_with(quote(s / "w") + " --pixel 10,10", {"trace.json", "not valid JSON"});
}
