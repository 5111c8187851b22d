// pipetrace diff: two traces of one scene compared stage by stage, with bugs planted by hand
// into a copy of a trace (a span one pixel short, one pixel of the image changed), and two
// settings of the same scene.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cli_helpers.h"
#include "grade/compare.h"
#include "images.h"
#include "two_squares.h"

using nlohmann::json;

namespace {

// kTwoSquares (two_squares.h): E14 and E15 put the near square's sides x = +-1 at
// xs = +-1/3, pixel x = (xs + 1) / 2 * 20 = 6.67 and 13.33, so its span on every row it covers
// holds the centres i + 1/2 for i = 7 .. 12.

struct Traces {
  Scratch s;
  std::string a, b;
  explicit Traces(const std::string& name) : s(name), a(s / "a"), b(s / "b") {
    std::ofstream(s / "scene.json") << kTwoSquares;
    REQUIRE(pipetrace("trace " + quote(s / "scene.json") + " -o " + quote(a), s).code == 0);
    fs::copy(a, b, fs::copy_options::recursive);
  }
  Run diff(const std::string& extra = "") const {
    return pipetrace("diff " + quote(a) + " " + quote(b) + " " + extra, s);
  }
};

const json& stage(const json& r, const std::string& name) {
  for (const json& s : r["stages"])
    if (s["stage"] == name) return s;
  FAIL("no stage " << name);
  static const json none;
  return none;
}

void no_difference_in(const json& r, std::initializer_list<const char*> stages) {
  for (const char* name : stages) {
    const json& s = stage(r, name);
    CHECK_MESSAGE(s["differing"] == 0, name);
    CHECK_MESSAGE(s["only_in_a"] == 0, name);
    CHECK_MESSAGE(s["only_in_b"] == 0, name);
    CHECK_MESSAGE(s["records_a"].get<int>() > 0, name);
  }
}

}  // namespace

TEST_CASE("diff: a trace and its copy agree everywhere, and diff exits 0") {
  Traces t("diff-same");
  const Run r = t.diff("--json");
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const json j = json::parse(r.out);
  CHECK(j["same"] == true);
  CHECK(j["where_they_part"] == "");
  no_difference_in(j, {"world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"});
  for (const json& i : j["images"]) {
    CHECK(i["pixels"] == 400);
    CHECK(i["differing"] == 0);
  }
  CHECK(t.diff().out.find("no differences") != std::string::npos);
}

TEST_CASE("diff: a span one pixel short is found in the raster stage, and nowhere before it") {
  Traces t("diff-short-span");
  // Plant the bug: the near square's span on row 10 ends at pixel 11, not 12.
  json raster = read_json(t.b + "/06-raster.json");
  int planted = 0;
  for (json& rec : raster["records"])
    if (rec["polygon"] == 0 && rec["scanline"] == 10) {
      REQUIRE(rec["first"] == 7);  // by hand, above
      REQUIRE(rec["last"] == 12);
      rec["last"] = 11, ++planted;
    }
  REQUIRE(planted == 1);
  std::ofstream(t.b + "/06-raster.json") << raster.dump();
  const Run r = t.diff("--json");
  CHECK_MESSAGE(r.code == 1, r.err);
  const json j = json::parse(r.out);
  CHECK(j["same"] == false);
  // The grader's first divergence names the pixel that is missing and E17's rule for it.
  const std::string part = j["where_they_part"];
  CHECK(part.find("scanline 10 of polygon 0") != std::string::npos);
  CHECK(part.find("pixel 12") != std::string::npos);
  CHECK(part.find("E17") != std::string::npos);
  CHECK(j["view"] == "#stage=raster&polygon=0&scanline=10");  // the viewer opens that span
  no_difference_in(j, {"world", "eye", "cull", "clip", "screen", "depth", "shade"});
  const json& ras = stage(j, "raster");
  CHECK(ras["differing"] == 1);
  CHECK(ras["first"][0] == R"({"polygon":0,"scanline":10}: last is 12 in A, 11 in B)");
  for (const json& i : j["images"]) CHECK(i["differing"] == 0);  // the images were not touched
}

TEST_CASE("diff: one pixel of the image changed is counted, located and drawn in the picture") {
  Traces t("diff-one-pixel");
  pt::ImageFormat f;
  std::vector<uint8_t> px = pt::test::read_image<uint8_t>(t.b + "/colour.png", f);
  REQUIRE(f.width == 20);
  REQUIRE(f.channels == 3);
  // Pixel (10, 10) is the near red square's: 0.8, 0.1, 0.1 in 8 bits, round(255 x) = 204, 26, 26.
  const size_t p = 3 * (10 * 20 + 10);
  REQUIRE(px[p] == 204);
  REQUIRE(px[p + 1] == 26);
  px[p] = px[p + 1] = px[p + 2] = 0;  // planted: black
  pt::test::write_image(t.b + "/colour.png", 20, 20, 3, px.data());
  const Run r = t.diff("--json -o " + quote(t.s / "pictures"));
  CHECK_MESSAGE(r.code == 1, r.err);
  const json j = json::parse(r.out);
  const std::string part = j["where_they_part"];
  CHECK(part.find("colour.png") != std::string::npos);
  CHECK(part.find("(10, 10)") != std::string::npos);
  CHECK(j["view"] == "#stage=shade&pixel=10,10");
  no_difference_in(j, {"world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"});
  const json& colour = j["images"][0];
  CHECK(colour["image"] == "colour.png");
  CHECK(colour["differing"] == 1);
  CHECK(colour["first_pixels"] == json::parse("[[10, 10]]"));
  CHECK(colour["largest"].get<double>() == doctest::Approx(204));  // levels: 204 - 0
  CHECK(j["images"][1]["differing"] == 0);
  // The picture: |A - B| x 4, clamped: red 4 x 204/255 > 1 -> 255; green and blue
  // 4 x 26/255 = 0.408 -> 104. Every other pixel black.
  std::vector<uint8_t> d = pt::test::read_image<uint8_t>(t.s / "pictures/colour-diff.png", f);
  REQUIRE(d.size() == 3 * 400);
  for (size_t q = 0; q < 400; ++q)
    for (int c = 0; c < 3; ++c) {
      const int want = q == 10 * 20 + 10 ? (c == 0 ? 255 : 104) : 0;
      CHECK_MESSAGE(int(d[3 * q + c]) == want, "pixel " << q % 20 << "," << q / 20);
    }
}

TEST_CASE("diff: two depth formats of one scene part at the final depth buffer, where covered") {
  Traces t("diff-settings");
  fs::remove_all(t.b);
  REQUIRE(pipetrace("trace " + quote(t.s / "scene.json") + " -o " + quote(t.b) +
                        " --depth-format unorm16",
                    t.s)
              .code == 0);
  const Run r = t.diff("--json");
  CHECK_MESSAGE(r.code == 1, r.err);
  const json j = json::parse(r.out);
  CHECK(j["overrides_a"] == json::object());
  CHECK(j["overrides_b"] == json::parse(R"({"depth.format": "unorm16"})"));
  // The grader compares only traces made with the same options: diff says so.
  CHECK(j["grader_not_used"].get<std::string>().find("overrides") != std::string::npos);
  // Every record is the same (the depth stage's hold counts, not depths); the buffer is not.
  no_difference_in(j, {"world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"});
  CHECK(j["images"][0]["differing"] == 0);  // unlit: the same colours
  const json& depth = j["images"][1];
  CHECK(depth["image"] == "depth.exr");
  // By hand: the far square (ze = 5, x = +-2 -> xs = +-0.4 -> pixels 6 .. 13 on rows 6 .. 13)
  // covers 64 pixels, the near one inside it; each holds E14's zs = F (1 - D/ze) / (F - D),
  // 0.74074 (near) or 0.88889 (far), in float32 in A and as round(zs 65535) / 65535 in B:
  // they differ by more than the grader's 1e-6 at every covered pixel, and nowhere else.
  CHECK(depth["differing"] == 64);
  CHECK(depth["first_pixels"][0] == json::parse("[6, 6]"));
  double largest = 0;
  for (double ze : {3.0, 5.0}) {
    const double zs = 10 * (1 - 1 / ze) / 9;
    largest = std::max(largest, std::abs(double(float(zs)) - std::round(zs * 65535) / 65535));
  }
  CHECK(depth["largest"].get<double>() == doctest::Approx(largest).epsilon(1e-3));
  CHECK(std::string(j["where_they_part"]) ==
        "the final depth.exr: 64 pixels differ, the first at [6,6]");
}

TEST_CASE("diff: traces of two scenes, or a folder that is no trace, are refused with exit 2") {
  Traces t("diff-refused");
  fs::create_directories(t.s / "other");
  std::ofstream(t.s / "other/scene.json")
      << std::string(kTwoSquares).replace(std::string(kTwoSquares).find("0.8"), 3, "0.7");
  REQUIRE(
      pipetrace("trace " + quote(t.s / "other/scene.json") + " -o " + quote(t.b) + " --no-pictures",
                t.s)
          .code == 0);
  Run r = t.diff();
  CHECK(r.code == 2);
  CHECK(r.err.find("different scenes") != std::string::npos);
  r = pipetrace("diff " + quote(t.a) + " " + quote(t.s / "missing"), t.s);
  CHECK(r.code == 2);
  CHECK(r.err.find(t.s / "missing") != std::string::npos);
  CHECK(r.out.empty());
}

TEST_CASE("diff and grade: a divergence's viewer address is its stage and what its opening names") {
  using pt::grade::view_address;
  CHECK(view_address("raster: scanline 10 of polygon 0: pixel 12 MISSING") ==
        "#stage=raster&polygon=0&scanline=10");
  CHECK(view_address("depth: polygon 3, pixel (4, 5): z: expected 0.5, got 0.6") ==
        "#stage=depth&polygon=3&pixel=4,5");
  CHECK(view_address("shade: the final image (colour.png) at pixel (10, 10): expected 204") ==
        "#stage=shade&pixel=10,10");
  // Only the grader's own opening is read: a value after it (perhaps the submission's) is not.
  CHECK(view_address("cull: polygon 2: expected verdict visible, got polygon 9 scanline 4") ==
        "#stage=cull&polygon=2");
  CHECK(view_address("the submission's 03-cull.json: not valid JSON") == "");
  CHECK(view_address("") == "");
}
