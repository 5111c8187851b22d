// pipetrace explain: a pixel's history read back from a windowed trace.
#include <doctest/doctest.h>

#include <string>

#include "cli_helpers.h"
#include "two_squares.h"

using nlohmann::json;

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
  REQUIRE(
      pipetrace(
          "trace " + quote(s / "scene.json") + " -o " + quote(s / "t") + " --window 9,9,12,12", s)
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
  REQUIRE(pipetrace(
              "trace " + quote(s / "scene.json") + " -o " + quote(s / "t") + " --window 0,0,2,2", s)
              .code == 0);
  const Run r = pipetrace("explain " + quote(s / "t") + " --pixel 0,0 --json", s);
  REQUIRE(r.code == 0);
  const json h = json::parse(r.out);
  CHECK(h["spans"].empty());
  CHECK(h["fragments"].empty());
  CHECK(h["final"]["colour"] == "background");
}

TEST_CASE("explain: clear errors, never a crash") {
  Scratch s("explain-errors");
  write_file(s / "scene.json", kTwoSquares);
  REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(s / "nowindow"), s).code ==
          0);
  REQUIRE(
      pipetrace(
          "trace " + quote(s / "scene.json") + " -o " + quote(s / "w") + " --window 9,9,12,12", s)
          .code == 0);
  auto fails_with = [&](const std::string& args, std::initializer_list<const char*> parts) {
    const Run r = pipetrace("explain " + args, s);
    INFO("explain " << args << " -> " << r.code << ": " << r.err);
    CHECK(r.code == 1);
    for (const char* p : parts) CHECK(r.err.find(p) != std::string::npos);
  };
  // One case, not SUBCASEs: doctest would re-run the two traces above for every subcase.
  // a trace without a window says how to make one
  fails_with(quote(s / "nowindow") + " --pixel 10,10", {"no pixel window", "--window 10,10,11,11"});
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
