// Samples per pixel: the stages draw on a grid 2 or 4 times the image each way, and each pixel
// is the mean of its samples. Values by hand from where a square's edge crosses a pixel.
#include <doctest/doctest.h>

#include "run/pipeline.h"
#include "scene/load.h"

using namespace pt;

namespace {

// An unlit white square at ze = 2 seen by a camera with D = h = 1 on an 8 x 8 image: pixel
// x = (xe / ze + 1) / 2 * 8, so its left edge xe = 0.15 falls at pixel x = 4.3.
Scene square(int samples) {
  const std::string json = R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
    "camera": {"D": 1, "F": 10, "h": 1}, "shading": "none", "raster": {"samples": )" +
                           std::to_string(samples) + R"(},
    "objects": [{"vertices": [[0.15, -3, 2], [0.15, 3, 2], [3, 3, 2], [3, -3, 2]], "faces": [[0, 1, 2, 3]], "cull": false,
                 "material": {"color": [1, 1, 1]}}]})";
  return parse_scene(json, "samples.json", ".");
}

float red_at(const Scene& s, int i, int j) {
  Recorder off;
  const RunResult r = run_pipeline(s, make_plan(s, PlanOptions{}), off);
  const Frame& f = r.output();
  REQUIRE(f.width == 8);
  REQUIRE(f.height == 8);
  return f.rgb[3 * (size_t(j) * 8 + i)];
}

}  // namespace

TEST_CASE("samples: the sample grid is the image times 1, 2 or 4 each way") {
  CHECK(square(1).width == 8);
  CHECK(square(4).width == 16);
  CHECK(square(16).height == 32);
  CHECK(square(16).image_width() == 8);
}

TEST_CASE("samples: a pixel cut by an edge at x = 4.3 is 1, 1/2 or 3/4 covered") {
  // 1 sample: the centre 4.5 is right of the edge. 4 samples: 4.25 is left, 4.75 right (1/2).
  // 16: 4.125 left; 4.375, 4.625, 4.875 right (3/4). Pixel 3 lies wholly left of the edge.
  CHECK(red_at(square(1), 4, 3) == 1.0f);
  CHECK(red_at(square(4), 4, 3) == 0.5f);
  CHECK(red_at(square(16), 4, 3) == 0.75f);
  for (int n : {1, 4, 16}) CHECK(red_at(square(n), 3, 3) == 0.0f);
  for (int n : {1, 4, 16}) CHECK(red_at(square(n), 6, 3) == 1.0f);
}

TEST_CASE("samples: anything but 1, 4 or 16 is refused, naming the key") {
  for (int n : {0, 2, 9, 17}) {
    std::string what;
    try {
      square(n);
    } catch (const InputError& e) {
      what = e.what();
    }
    CHECK(what.find("samples.json: raster.samples") == 0);
  }
  // 16 samples of a 16384-wide image would be a 65536-wide grid.
  const std::string big =
      R"({"pipetrace": 1, "image": {"width": 16384, "height": 4}, "raster": {"samples": 16}, "objects": []})";
  CHECK_THROWS_WITH_AS(parse_scene(big, "big.json", "."), doctest::Contains("sample grid"),
                       InputError);
}
