// The z-buffer (E19) and depth along a span (E18), with zs worked by hand from E14.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "pipeline/stages.h"
#include "plan/plan.h"
#include "scene/load.h"

using namespace pt;

namespace {

struct V {
  double x, y, z;
};

struct DepthRun {
  RasterOut raster;
  DepthOut depth;
  // which ScreenOut polygon owns pixel (i, j), or -1 for the background
  int owner(int i, int j) const {
    const int32_t s = depth.owner[size_t(j) * depth.width + i];
    return s < 0 ? -1 : int(raster.spans[s].polygon);
  }
  float z(int i, int j) const { return depth.z[size_t(j) * depth.width + i]; }
};

DepthRun run_depth(int w, int h, const std::vector<std::vector<V>>& polys, bool depth_test = true) {
  Scene s;
  s.width = w, s.height = h;
  ScreenOut screen;
  for (uint32_t k = 0; k < polys.size(); ++k) {
    for (const V& v : polys[k]) screen.vertices.push_back({v.x, v.y, v.z, 1.0});
    screen.close(k);
  }
  Plan plan;
  plan.depth_test = depth_test;
  DepthRun r;
  r.raster = raster_stage(s, screen, nullptr);
  r.depth = depth_stage(s, plan, screen, r.raster, nullptr);
  REQUIRE(r.depth.width == w);
  REQUIRE(r.depth.height == h);
  REQUIRE(r.depth.z.size() == size_t(w * h));
  return r;
}

// Axis-aligned squares in pixel coordinates, clockwise on screen, at one depth.
std::vector<V> square(double x0, double y0, double x1, double y1, double z) {
  return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
}

bool in_small(int i, int j) { return i >= 1 && i <= 2 && j >= 1 && j <= 2; }  // [1,3) x [1,3)

DepthRun run_scene(const std::string& json) {
  const Scene s = parse_scene(json, "test.json", ".");
  const Plan plan = make_plan(s);
  REQUIRE(plan.depth_test);
  const WorldOut world = world_stage(s, plan, nullptr);
  const EyeOut eye = eye_stage(s, world);
  const CullOut cull = cull_stage(s, world, eye, nullptr);
  const ClipOut clip = clip_stage(s, plan, world, eye, cull, nullptr);
  const ScreenOut screen = screen_stage(s, clip);
  DepthRun r;
  r.raster = raster_stage(s, screen, nullptr);
  r.depth = depth_stage(s, plan, screen, r.raster, nullptr);
  return r;
}

// A square at eye depth ze spanning xe in [x0, x1], ye in [y0, y1], clockwise as seen.
std::string eye_square(double x0, double x1, double y0, double y1, double ze) {
  auto n = [](double v) { return ojson(v).dump(); };
  return R"({"vertices": [[)" + n(x0) + "," + n(y1) + "," + n(ze) + "],[" + n(x1) + "," + n(y1) +
         "," + n(ze) + "],[" + n(x1) + "," + n(y0) + "," + n(ze) + "],[" + n(x0) + "," + n(y0) +
         "," + n(ze) + R"(]], "faces": [[0, 1, 2, 3]]})";
}

// Camera for the scene tests: D = 1, F = 5, h = 1 on a 4 x 4 image (a = 1), so E14 gives
//   xs = xe/ze, ys = ye/ze, zs = F(1 - D/ze)/(F - D) = 1.25 (1 - 1/ze).
const std::string kCamera =
    R"("image": {"width": 4, "height": 4}, "camera": {"D": 1, "F": 5, "h": 1}, )";

}  // namespace

// ---------------------------------------------------------------------------------------------
// E19 on hand-made screen polygons.

TEST_CASE("E19: the z-buffer starts at the far plane, z = 1, with no owner") {
  const DepthRun r = run_depth(3, 2, {});
  for (float z : r.depth.z) CHECK(z == 1.0f);
  for (int32_t o : r.depth.owner) CHECK(o == -1);
}

TEST_CASE("E19: the nearer polygon wins when it is drawn last") {
  // big [0,4]^2 at z = 0.5 covers every centre; small [1,3]^2 at z = 0.25 covers i, j in {1, 2}.
  const DepthRun r = run_depth(4, 4, {square(0, 0, 4, 4, 0.5), square(1, 1, 3, 3, 0.25)});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(r.owner(i, j) == (in_small(i, j) ? 1 : 0));
      CHECK(r.z(i, j) == doctest::Approx(in_small(i, j) ? 0.25 : 0.5).epsilon(1e-7));
    }
}

TEST_CASE("E19: the nearer polygon wins when it is drawn first") {
  const DepthRun r = run_depth(4, 4, {square(1, 1, 3, 3, 0.25), square(0, 0, 4, 4, 0.5)});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(r.owner(i, j) == (in_small(i, j) ? 0 : 1));
      CHECK(r.z(i, j) == doctest::Approx(in_small(i, j) ? 0.25 : 0.5).epsilon(1e-7));
    }
}

TEST_CASE("E19: on exactly equal depth the first drawn wins") {
  const DepthRun ab = run_depth(4, 4, {square(0, 0, 4, 4, 0.5), square(1, 1, 3, 3, 0.5)});
  const DepthRun ba = run_depth(4, 4, {square(1, 1, 3, 3, 0.5), square(0, 0, 4, 4, 0.5)});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(ab.owner(i, j) == 0);                         // big first: it keeps every pixel
      CHECK(ba.owner(i, j) == (in_small(i, j) ? 0 : 1));  // small first: it keeps its own
      CHECK(ab.z(i, j) == 0.5f);
    }
}

TEST_CASE("E19: a polygon exactly on the far plane (zs = 1) is never drawn") {
  const DepthRun alone = run_depth(4, 4, {square(0, 0, 4, 4, 1.0)});
  CHECK(alone.raster.spans.size() == 4);  // it is rasterized: 4 rows
  for (int32_t o : alone.depth.owner) CHECK(o == -1);
  for (float z : alone.depth.z) CHECK(z == 1.0f);
  // and under a nearer one it changes nothing either
  const DepthRun under = run_depth(4, 4, {square(1, 1, 3, 3, 0.75), square(0, 0, 4, 4, 1.0)});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) CHECK(under.owner(i, j) == (in_small(i, j) ? 0 : -1));
}

TEST_CASE("E19: without the depth test pixels are written in draw order") {
  const DepthRun r = run_depth(4, 4, {square(1, 1, 3, 3, 0.25), square(0, 0, 4, 4, 0.5)}, false);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) CHECK(r.owner(i, j) == 1);
}

TEST_CASE("E18: depth along a span is linear in screen space, at pixel centres") {
  // The plane z = 0.2 + 0.1 x + 0.05 y through (0,0): 0.2, (4,0): 0.6, (4,4): 0.8, (0,4): 0.4.
  // At centre (i + 1/2, j + 1/2): z = 0.2 + 0.1 (i + 0.5) + 0.05 (j + 0.5), e.g. (0,0): 0.275,
  // (3,0): 0.575, (0,3): 0.425, (3,3): 0.725.
  const DepthRun r = run_depth(4, 4, {{{0, 0, 0.2}, {4, 0, 0.6}, {4, 4, 0.8}, {0, 4, 0.4}}});
  CHECK(r.z(0, 0) == doctest::Approx(0.275).epsilon(1e-6));
  CHECK(r.z(3, 0) == doctest::Approx(0.575).epsilon(1e-6));
  CHECK(r.z(0, 3) == doctest::Approx(0.425).epsilon(1e-6));
  CHECK(r.z(3, 3) == doctest::Approx(0.725).epsilon(1e-6));
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(r.z(i, j) == doctest::Approx(0.2 + 0.1 * (i + 0.5) + 0.05 * (j + 0.5)).epsilon(1e-6));
    }
}

TEST_CASE("E19: two triangles crossing in depth each win where they are nearer") {
  // Both cover [0,4]^2. A: z = 0.2 + 0.1 x (0.25 .. 0.55 at centres); B: z = 0.6 - 0.1 x
  // (0.55 .. 0.25). They cross at x = 2, between centres 1.5 and 2.5: A owns columns 0, 1.
  const DepthRun r = run_depth(4, 4,
                               {{{0, 0, 0.2}, {4, 0, 0.6}, {4, 4, 0.6}, {0, 4, 0.2}},
                                {{0, 0, 0.6}, {4, 0, 0.2}, {4, 4, 0.2}, {0, 4, 0.6}}});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(r.owner(i, j) == (i < 2 ? 0 : 1));
      const double za = 0.2 + 0.1 * (i + 0.5), zb = 0.6 - 0.1 * (i + 0.5);
      CHECK(r.z(i, j) == doctest::Approx(std::min(za, zb)).epsilon(1e-6));
    }
}

// ---------------------------------------------------------------------------------------------
// E19 through the whole pipeline, with zs from E14 by hand.

TEST_CASE("E19 E14: the nearer of two squares wins through the pipeline, zs from ze") {
  // Object 0 "far-plane": ze = 5 = F, xe, ye in [-5, 5]: fills the image, zs = 1.25 (1 - 1/5) = 1.
  // Object 1 "near": ze = 1.25, xe, ye in [-0.625, 0.625]: xs, ys in [-0.5, 0.5], pixels [1,3]^2,
  //   zs = 1.25 (1 - 0.8) = 0.25.
  // Object 2 "mid": ze = 2, xe in [-2, 0], ye in [-2, 2]: xs in [-1, 0] -> px in [0, 2], all rows;
  //   zs = 1.25 (1 - 0.5) = 0.625. Drawn after "near", so near is first and must still win.
  const DepthRun r = run_scene(
      R"({"pipetrace": 1, )" + kCamera + R"("objects": [)" + eye_square(-5, 5, -5, 5, 5) + "," +
      eye_square(-0.625, 0.625, -0.625, 0.625, 1.25) + "," + eye_square(-2, 0, -2, 2, 2) + "]}");
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      const size_t p = size_t(j) * 4 + i;
      const int32_t span = r.depth.owner[p];
      if (in_small(i, j)) {
        CHECK(r.depth.z[p] == doctest::Approx(0.25).epsilon(1e-7));
        CHECK(span >= 0);
      } else if (i < 2) {
        CHECK(r.depth.z[p] == doctest::Approx(0.625).epsilon(1e-7));
        CHECK(span >= 0);
      } else {
        CHECK(r.depth.z[p] == 1.0f);  // only the far-plane square is here, and it is never drawn
        CHECK(span == -1);
      }
    }
}

TEST_CASE("E19 E14: coplanar squares from two objects: the first drawn wins through the pipeline") {
  // Both at ze = 2 (zs = 0.625), the first covers the left half (px [0,2]), the second the whole
  // image: the first keeps its pixels, the second gets the rest.
  const DepthRun r =
      run_scene(R"({"pipetrace": 1, )" + kCamera + R"("objects": [)" + eye_square(-2, 0, -2, 2, 2) +
                "," + eye_square(-2, 2, -2, 2, 2) + "]}");
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(r.owner(i, j) == (i < 2 ? 0 : 1));
      CHECK(r.z(i, j) == doctest::Approx(0.625).epsilon(1e-7));
    }
}

TEST_CASE("E18 E14: a tilted plane's depth at each pixel centre is F(1 - D/ze)/(F - D)") {
  // The plane ze = 2 + xe/4. With xs = xe/ze: ze = 2 + xs ze/4, so ze = 2/(1 - xs/4) and
  // 1/ze = (1 - xs/4)/2; zs = 1.25 (1 - 1/ze) = 1.25 - 0.625 (1 - xs/4) = 0.625 + 0.15625 xs.
  // Pixel centres: xs = (i + 1/2)/2 - 1 = -0.75, -0.25, 0.25, 0.75 -> zs = 0.5078125, 0.5859375,
  // 0.6640625, 0.7421875, whatever the row. The quad reaches xs, ys = +-1.5 (clipped to the image):
  // at xs = -1.5, ze = 2/1.375 = 16/11; at xs = 1.5, ze = 2/0.625 = 3.2; xe = xs ze, ye = ys ze.
  const double z1 = 16.0 / 11.0, z2 = 3.2;
  auto n = [](double v) { return ojson(v).dump(); };
  auto vtx = [&](double xs, double ys, double ze) {
    return "[" + n(xs * ze) + "," + n(ys * ze) + "," + n(ze) + "]";
  };
  const std::string quad = R"({"vertices": [)" + vtx(-1.5, 1.5, z1) + "," + vtx(1.5, 1.5, z2) +
                           "," + vtx(1.5, -1.5, z2) + "," + vtx(-1.5, -1.5, z1) +
                           R"(], "faces": [[0, 1, 2, 3]]})";
  // A second object far behind it, so the planner keeps the z-buffer.
  const DepthRun r = run_scene(R"({"pipetrace": 1, )" + kCamera + R"("objects": [)" + quad + "," +
                               eye_square(-4.5, 4.5, -4.5, 4.5, 4.5) + "]}");
  const double want[4] = {0.5078125, 0.5859375, 0.6640625, 0.7421875};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(j);
      CHECK(r.owner(i, j) == 0);
      CHECK(r.z(i, j) == doctest::Approx(want[i]).epsilon(1e-6));
    }
}
