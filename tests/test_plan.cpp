// The planner (pt::make_plan): which stages and effects a scene needs, and the proof that the
// reduced plan draws the same image as the full plan (PlanOptions{true}).
//
// Expected classifications and pixel values are worked out by hand from E9-E15 and E24 for
// scenes simple enough to do so; see the comments next to each.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "plan/plan.h"
#include "run/pipeline.h"
#include "scene/load.h"

using pt::ojson;
using pt::Stage;

namespace {

const std::string kLesson = std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json";

ojson lesson_json() {
  std::ifstream in(kLesson);
  std::stringstream ss;
  ss << in.rdbuf();
  return ojson::parse(ss.str());
}

pt::Scene parse(const ojson& j) { return pt::parse_scene(j.dump(), "plan-test.json", "."); }

pt::Frame render(const pt::Scene& s, const pt::Plan& p) {
  pt::Recorder off;  // records nothing
  return pt::run_pipeline(s, p, off).frame;
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The lesson scene with only its cube (objects[1]), optionally with another transform.
ojson lone_cube(const ojson* transform = nullptr) {
  ojson j = lesson_json();
  ojson cube = j["objects"][1];
  REQUIRE(cube["name"] == "cube");
  if (transform) cube["transform"] = *transform;
  j["objects"] = ojson::array({cube});
  return j;
}

ojson cube_transform(double rx, double ry, double rz, double tx = 0, double ty = -0.2,
                     double tz = 2) {
  return ojson::array({{{"scale", 0.8}},
                       {{"rotate_x", rx}},
                       {{"rotate_y", ry}},
                       {{"rotate_z", rz}},
                       {{"translate", {tx, ty, tz}}}});
}

// An L-shaped prism: the L (0,0)-(2,0)-(2,1)-(1,1)-(1,2)-(0,2) in x, y, extruded from z = 0
// to z = 1. Closed (every edge shared by two faces in opposite directions), faces oriented
// outwards (clockwise seen from outside, E9), convex faces, but the solid is not convex:
// corner (1, 2) lies in front of the face y = 1 that runs from (2, 1) to (1, 1).
ojson l_prism() {
  // Outline, counter-clockwise seen from +z: a h b c d e f g, bottom 0-7 then top 8-15.
  const double xy[8][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 1}};
  ojson v = ojson::array();
  for (int z = 0; z < 2; ++z)
    for (auto& p : xy) v.push_back({p[0], p[1], double(z)});
  ojson f = ojson::array();
  // Bottom caps (outward -z: clockwise seen from +z), top caps (outward +z: counter-clockwise).
  for (const char* s :
       {"[0,7,4,1]", "[1,4,3,2]", "[7,6,5,4]", "[8,9,12,15]", "[9,10,11,12]", "[15,12,13,14]"})
    f.push_back(ojson::parse(s));
  for (int k = 0; k < 8; ++k) {
    int p = k, q = (k + 1) % 8;
    f.push_back({p, q, q + 8, p + 8});
  }
  return {{"name", "L"}, {"vertices", v}, {"faces", f}};
}

// Two unit cubes in one object: closed, but not convex.
ojson two_cubes() {
  ojson j = lesson_json()["objects"][1];
  ojson v = ojson::array(), f = ojson::array();
  for (double dx : {-1.5, 1.5})
    for (const auto& p : j["vertices"])
      v.push_back(
          {p[0].get<double>() * 0.5 + dx, p[1].get<double>() * 0.5, p[2].get<double>() * 0.5 + 3});
  for (int c = 0; c < 2; ++c)
    for (const auto& face : j["faces"]) {
      ojson g = ojson::array();
      for (const auto& i : face) g.push_back(i.get<int>() + 8 * c);
      f.push_back(g);
    }
  return {{"name", "two cubes"}, {"vertices", v}, {"faces", f}};
}

int count_not(const pt::Frame& f, pt::dvec3 bg) {
  int n = 0;
  for (size_t p = 0; p + 2 < f.rgb.size(); p += 3)
    n += !(f.rgb[p] == float(bg.r) && f.rgb[p + 1] == float(bg.g) && f.rgb[p + 2] == float(bg.b));
  return n;
}

size_t distinct_colours(const pt::Frame& f) {
  std::set<std::tuple<float, float, float>> s;
  for (size_t p = 0; p + 2 < f.rgb.size(); p += 3) s.insert({f.rgb[p], f.rgb[p + 1], f.rgb[p + 2]});
  return s.size();
}

pt::dvec3 pixel(const pt::Frame& f, int i, int j) {
  size_t p = 3 * (size_t(j) * f.width + i);
  return {f.rgb[p], f.rgb[p + 1], f.rgb[p + 2]};
}

// A camera at the origin looking down +z with D = 1, F = 10, h = 1 and a square 64 x 64 image,
// so eye space is world space and (E10) x = xe, y = ye, z = (10/9)(ze - 1), w = ze.
ojson simple_scene() {
  return ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 64, "height": 64, "background": [0.1, 0.2, 0.3] },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "objects": []
  })");
}

// A square of half-size s at depth z, centred on x = dx, clockwise as seen from the eye
// (front-facing).
ojson square(const std::string& name, double z, double s, double dx = 0) {
  return {{"name", name},
          {"vertices", {{dx - s, -s, z}, {dx - s, s, z}, {dx + s, s, z}, {dx + s, -s, z}}},
          {"faces", {{0, 1, 2, 3}}}};
}

}  // namespace

// ---------------------------------------------------------------------------------- (a)

TEST_CASE("plan: a lone closed convex cube with culling needs no depth test") {
  pt::Scene s = parse(lone_cube());
  std::string why;
  CHECK(pt::closed_convex(s.objects[0], why));
  pt::Plan p = pt::make_plan(s);
  CHECK_FALSE(p.depth_test);
  CHECK(p.reduced(Stage::Depth));
  INFO("why: " << p.why[int(Stage::Depth)]);
  CHECK(has(p.why[int(Stage::Depth)], "convex"));
  CHECK(has(p.why[int(Stage::Depth)], "cull"));
  // The full plan always depth-tests.
  pt::Plan full = pt::make_plan(s, pt::PlanOptions{true});
  CHECK(full.depth_test);
  CHECK_FALSE(full.reduced(Stage::Depth));
  // The trace says the stage ran reduced, and what it left out; the other stages did all their
  // work.
  CHECK(p.left_out[int(Stage::Depth)] == "the depth test (E19)");
  const pt::ojson stages = p.to_json()["stages"];
  CHECK(stages[int(Stage::Depth)]["work"] == "reduced");
  CHECK(stages[int(Stage::Depth)]["left_out"] == "the depth test (E19)");
  CHECK(stages[int(Stage::Raster)]["work"] == "full");
  CHECK_FALSE(stages[int(Stage::Raster)].contains("left_out"));
  for (const auto& st : stages) CHECK_FALSE(st.contains("run"));
}

TEST_CASE("plan: the depth test comes back when culling cannot solve visibility alone") {
  SUBCASE("a second object in view") {
    ojson j = lone_cube();
    j["objects"].push_back(lesson_json()["objects"][2]);  // the sail
    pt::Plan p = pt::make_plan(parse(j));
    CHECK(p.depth_test);
    CHECK_FALSE(p.reduced(Stage::Depth));
    CHECK(has(p.why[int(Stage::Depth)], "2 objects"));
  }
  SUBCASE("culling off for the cube") {
    ojson j = lone_cube();
    j["objects"][0]["cull"] = false;
    pt::Plan p = pt::make_plan(parse(j));
    CHECK(p.depth_test);
    CHECK(has(p.why[int(Stage::Depth)], "culling is off"));
  }
  SUBCASE("culling off for the whole scene") {
    ojson j = lone_cube();
    j["cull"] = false;
    pt::Plan p = pt::make_plan(parse(j));
    CHECK(p.depth_test);
    CHECK(p.reduced(Stage::Cull));
  }
  SUBCASE("the cube without its last face is not closed") {
    ojson j = lone_cube();
    j["objects"][0]["faces"].erase(5);
    pt::Scene s = parse(j);
    std::string why;
    CHECK_FALSE(pt::closed_convex(s.objects[0], why));
    CHECK(has(why, "not closed"));
    // Face 5 was 0-1-5-4: of the edges left without a twin, 0->4 (of face 2, 0-4-7-3) comes first.
    CHECK(has(why, "edge 0-4 does not"));
    pt::Plan p = pt::make_plan(s);
    CHECK(p.depth_test);
    CHECK(has(p.why[int(Stage::Depth)], "not closed"));
  }
  SUBCASE("the cube with a face twice is not closed") {
    // Face 0 (0-3-2-1) again: its edges appear twice, so their twins (0->1 first) have two
    // opposites.
    ojson j = lone_cube();
    j["objects"][0]["faces"].push_back(j["objects"][0]["faces"][0]);
    std::string why;
    CHECK_FALSE(pt::closed_convex(parse(j).objects[0], why));
    CHECK(has(why, "edge 0-1 does not"));
  }
  SUBCASE("an L-shaped prism is closed but not convex") {
    ojson j = simple_scene();
    j["objects"].push_back(l_prism());
    j["objects"][0]["transform"] = ojson::parse(R"([{"translate": [-1, -1, 4]}])");
    pt::Scene s = parse(j);
    std::string why;
    CHECK_FALSE(pt::closed_convex(s.objects[0], why));
    CHECK(has(why, "not convex"));
    pt::Plan p = pt::make_plan(s);
    CHECK(p.depth_test);
    CHECK(has(p.why[int(Stage::Depth)], "not convex"));
  }
  SUBCASE("two cubes in one object are closed but not convex") {
    ojson j = lone_cube();
    j["objects"][0] = two_cubes();
    pt::Scene s = parse(j);
    std::string why;
    CHECK_FALSE(pt::closed_convex(s.objects[0], why));
    CHECK(has(why, "not convex"));
    CHECK(pt::make_plan(s).depth_test);
  }
  SUBCASE("a second object wholly behind the eye hides nothing: still no depth test") {
    ojson j = lone_cube();
    ojson behind = square("behind", -20, 1);  // the lesson's eye is at z = -5, looking towards +z
    j["objects"].push_back(behind);
    pt::Plan p = pt::make_plan(parse(j));
    REQUIRE(p.object_clip.size() == 2);
    CHECK(p.object_clip[1] == pt::ObjectClip::Reject);
    CHECK_FALSE(p.depth_test);
  }
}

// ---------------------------------------------------------------------------------- (b)

TEST_CASE(
    "plan: the reduced plan draws the lone cube exactly as the full plan, at many rotations") {
  const double rotations[][3] = {{0, 0, 0},     {0, 30, 0},    {0, 45, 0},   {0, 90, 0},
                                 {20, 30, 0},   {-35, 60, 10}, {45, 45, 45}, {80, 137, -20},
                                 {10, 200, 75}, {-60, 300, 33}};
  size_t most_colours = 0;
  for (const auto& r : rotations) {
    CAPTURE(r[0]);
    CAPTURE(r[1]);
    CAPTURE(r[2]);
    ojson t = cube_transform(r[0], r[1], r[2]);
    pt::Scene s = parse(lone_cube(&t));
    pt::Plan reduced = pt::make_plan(s);
    REQUIRE_FALSE(reduced.depth_test);  // otherwise the comparison shows nothing
    pt::Frame a = render(s, reduced);
    pt::Frame b = render(s, pt::make_plan(s, pt::PlanOptions{true}));
    CHECK(count_not(a, s.background) > 100);  // the cube is on screen
    CHECK(distinct_colours(a) >= 2);          // the background and at least one face
    most_colours = std::max(most_colours, distinct_colours(a));
    CHECK(a.rgb == b.rgb);
  }
  CHECK(most_colours >= 4);  // some rotation shows three faces, each shaded differently
}

TEST_CASE("plan: the reduced plan draws a lone cube crossing the image edge as the full plan") {
  ojson t = cube_transform(25, 40, 0, 4.5, 0.3, 2);  // x half-width at z = 2 is 3.5 * 4/3 = 4.67
  pt::Scene s = parse(lone_cube(&t));
  pt::Plan reduced = pt::make_plan(s);
  REQUIRE_FALSE(reduced.depth_test);
  CHECK(reduced.object_clip[0] == pt::ObjectClip::Clip);
  CHECK(has(reduced.object_why[0], "right"));
  pt::Frame a = render(s, reduced);
  CHECK(count_not(a, s.background) > 50);
  CHECK(a.rgb == render(s, pt::make_plan(s, pt::PlanOptions{true})).rgb);
}

TEST_CASE("plan: the reduced plan draws the default lesson scene as the full plan") {
  pt::Scene s = pt::load_scene(kLesson);
  pt::Frame a = render(s, pt::make_plan(s));
  pt::Frame b = render(s, pt::make_plan(s, pt::PlanOptions{true}));
  CHECK(a.width == 64);
  CHECK(a.height == 48);
  CHECK(distinct_colours(a) >= 4);
  CHECK(a.rgb == b.rgb);
  CHECK(a.depth == b.depth);
}

TEST_CASE(
    "plan: the reduced plan keeps E19 for a lone cube whose front face lies on the far plane") {
  // D = 1, F = 2, h = 1: E10 gives z = 2 ze - 2, w = ze, so the face ze = 2 has zs = 1 exactly.
  // E19: "a polygon lying exactly on the far plane is never drawn": the full plan shows only
  // the background, and the reduced plan (no z-buffer: culling solves visibility) must too.
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 16, "height": 16, "background": [0.1, 0.2, 0.3] },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 2, "h": 1 },
    "objects": [
      { "name": "cube", "material": { "color": [0.9, 0.3, 0.2] },
        "vertices": [[-0.5, -0.5, 2], [0.5, -0.5, 2], [0.5, 0.5, 2], [-0.5, 0.5, 2],
                     [-0.5, -0.5, 3], [0.5, -0.5, 3], [0.5, 0.5, 3], [-0.5, 0.5, 3]],
        "faces": [[0, 3, 2, 1], [4, 5, 6, 7], [0, 4, 7, 3], [1, 2, 6, 5], [3, 7, 6, 2], [0, 1, 5, 4]] }
    ]
  })");
  pt::Scene s = parse(j);
  pt::Plan reduced = pt::make_plan(s);
  REQUIRE_FALSE(reduced.depth_test);
  pt::Frame full = render(s, pt::make_plan(s, pt::PlanOptions{true}));
  CHECK(count_not(full, s.background) == 0);
  pt::Frame a = render(s, reduced);
  CHECK(count_not(a, s.background) == 0);
  CHECK(a.rgb == full.rgb);
}

TEST_CASE(
    "plan: the equality check can fail: without a depth test two overlapping quads draw wrongly") {
  // One object, two front-facing quads: A (near, z = 3) drawn first, B (far, z = 5) second,
  // overlapping around the image centre. A point light at the eye (intensity 1) and an ambient
  // 0.2 light them differently (E24, kd = 0.8, ks = 0, colour 0.5):
  //   A: centroid (0, 0, 3), N = (0, 0, -1), L = (0, 0, -1), N.L = 1 -> 0.5 (0.2 + 0.8) = 0.5
  //   B: centroid (1, 0, 5), L = (-1, 0, -5)/sqrt(26), N.L = 5/sqrt(26) -> 0.5 (0.2 + 0.8 *
  //   5/sqrt(26))
  ojson j = simple_scene();
  j["lights"] = ojson::parse(R"([{"type": "ambient", "intensity": [0.2, 0.2, 0.2]},
                                  {"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}])");
  j["objects"].push_back(ojson::parse(R"({
    "name": "pair", "material": { "color": [0.5, 0.5, 0.5], "ka": 1, "kd": 0.8, "ks": 0 },
    "vertices": [[-1, -1, 3], [-1, 1, 3], [1, 1, 3], [1, -1, 3],
                 [-0.5, -1, 5], [-0.5, 1, 5], [2.5, 1, 5], [2.5, -1, 5]],
    "faces": [[0, 1, 2, 3], [4, 5, 6, 7]] })"));
  pt::Scene s = parse(j);
  pt::Plan reduced = pt::make_plan(s);
  CHECK(reduced.depth_test);  // not closed: the planner keeps the z-buffer
  pt::Plan full = pt::make_plan(s, pt::PlanOptions{true});
  pt::Frame good = render(s, full);
  CHECK(render(s, reduced).rgb == good.rgb);

  // Pixel (32, 32), centre xs = ys = 1/64 in magnitude, lies inside both quads' projections
  // (A: |xs|, |ys| < 1/3; B: -0.1 < xs < 0.5, |ys| < 0.2).
  const double a = 0.5, b = 0.5 * (0.2 + 0.8 * 5.0 / std::sqrt(26.0));
  CHECK(pixel(good, 32, 32).r == doctest::Approx(a).epsilon(1e-6));

  pt::Plan forced = full;
  forced.depth_test = false;
  pt::Frame bad = render(s, forced);
  CHECK(pixel(bad, 32, 32).r == doctest::Approx(b).epsilon(1e-6));
  CHECK(bad.rgb != good.rgb);
}

TEST_CASE("plan: the equality check can fail: an L-shaped closed object without a depth test") {
  // Seen from (5, 0.5, 0.5) looking down -x, only the two +x faces face the eye (E9): the face
  // x = 2 (y in [0, 1], distance 3) and the face x = 1 (y in [1, 2], distance 4), drawn after it.
  // On screen (h = 0.5): the first covers ys in [-1/3, 1/3], the second ys in [1/4, 3/4]:
  // they overlap, and without a z-buffer the farther face is painted over the nearer one.
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 64, "height": 64 },
    "camera": { "eye": [5, 0.5, 0.5], "target": [0, 0.5, 0.5], "up": [0, 1, 0], "D": 1, "F": 20, "h": 0.5 },
    "lights": [{"type": "ambient", "intensity": [0.2, 0.2, 0.2]},
               {"type": "point", "position": [5, 0.5, 0.5], "intensity": [1, 1, 1]}],
    "objects": []
  })");
  j["objects"].push_back(l_prism());
  pt::Scene s = parse(j);
  pt::Plan reduced = pt::make_plan(s);
  CHECK(reduced.depth_test);
  CHECK(has(reduced.why[int(Stage::Depth)], "not convex"));
  pt::Plan full = pt::make_plan(s, pt::PlanOptions{true});
  pt::Frame good = render(s, full);
  CHECK(render(s, reduced).rgb == good.rgb);
  pt::Plan forced = full;
  forced.depth_test = false;
  CHECK(render(s, forced).rgb != good.rgb);
}

// ---------------------------------------------------------------------------------- (c)

TEST_CASE("plan: trivial accept and reject per object (E12)") {
  ojson j = simple_scene();
  j["cull"] = false;
  // inside: ze = 5, |x|, |y| <= 1: w+x = 5 + x > 0, near z = (10/9) 4 > 0, far (10 - 5)/9 > 0.
  j["objects"].push_back(square("inside", 5, 1));
  // behind the eye: ze = -5, |x|, |y| <= 0.5: w +- x = -5 +- x < 0 (left, right), likewise
  // bottom, top; near z = (10/9)(-6) < 0; far w - z = (10 + 5)/9 > 0 (not outside far).
  j["objects"].push_back(
      ojson::parse(R"({"name": "behind", "vertices": [[-0.5, -0.5, 0], [0, 0.5, 0], [0.5, -0.5, 0]],
                                          "faces": [[0, 1, 2]], "transform": [{"translate": [0, 0, -5]}]})"));
  // beyond F: ze = 20: far w - z = (10 - 20)/9 < 0; every other boundary is positive.
  j["objects"].push_back(square("beyond", 20, 1));
  // straddling near: a tilted rectangle from ze = 0.5 to 3, |x|, |y| <= 0.2: at ze = 0.5 near
  // z = (10/9)(-0.5) < 0 but w +- x = 0.5 -+ 0.2 > 0; at ze = 3 every boundary is positive.
  j["objects"].push_back(ojson::parse(
      R"({"name": "near", "vertices": [[-0.2, -0.2, 0.5], [-0.2, 0.2, 0.5], [0.2, 0.2, 3], [0.2, -0.2, 3]],
                                          "faces": [[0, 1, 2, 3]]})"));
  // straddling left: ze = 5, x from -10 to -2: w + x from -5 to 3.
  j["objects"].push_back(ojson::parse(
      R"({"name": "left", "vertices": [[-10, -1, 5], [-10, 1, 5], [-2, 1, 5], [-2, -1, 5]],
                                          "faces": [[0, 1, 2, 3]]})"));
  pt::Scene s = parse(j);
  pt::Plan p = pt::make_plan(s);
  REQUIRE(p.object_clip.size() == 5);
  REQUIRE(p.object_why.size() == 5);

  CHECK(p.object_clip[0] == pt::ObjectClip::Accept);
  CHECK(has(p.object_why[0], "accept"));

  CHECK(p.object_clip[1] == pt::ObjectClip::Reject);
  INFO("behind: " << p.object_why[1]);
  for (const char* plane : {"left", "right", "bottom", "top", "near"})
    CHECK(has(p.object_why[1], plane));
  CHECK_FALSE(has(p.object_why[1], "far"));

  CHECK(p.object_clip[2] == pt::ObjectClip::Reject);
  INFO("beyond: " << p.object_why[2]);
  CHECK(has(p.object_why[2], "far"));
  for (const char* plane : {"left", "right", "bottom", "top", "near"})
    CHECK_FALSE(has(p.object_why[2], plane));

  CHECK(p.object_clip[3] == pt::ObjectClip::Clip);
  INFO("near: " << p.object_why[3]);
  CHECK(has(p.object_why[3], "near"));
  for (const char* plane : {"left", "right", "bottom", "top", "far"})
    CHECK_FALSE(has(p.object_why[3], plane));

  CHECK(p.object_clip[4] == pt::ObjectClip::Clip);
  INFO("left: " << p.object_why[4]);
  CHECK(has(p.object_why[4], "left"));
  for (const char* plane : {"right", "bottom", "top", "near", "far"})
    CHECK_FALSE(has(p.object_why[4], plane));

  CHECK_FALSE(p.reduced(Stage::Clip));
  // The full plan sends everything through the clipper, and the images agree.
  pt::Plan full = pt::make_plan(s, pt::PlanOptions{true});
  for (auto c : full.object_clip) CHECK(c == pt::ObjectClip::Clip);
  pt::Frame a = render(s, p);
  CHECK(count_not(a, s.background) > 0);
  CHECK(a.rgb == render(s, full).rgb);
}

TEST_CASE(
    "plan: when every object is trivially accepted the clip stage only projects (reduced: no E13), same image") {
  ojson j = simple_scene();
  j["objects"].push_back(square("near square", 5, 1));
  // ze = 7, x from 1 to 2: w - x = 5 > 0; it overlaps the first square on screen
  // (xs in [1/7, 2/7] against [-0.2, 0.2]) behind it.
  j["objects"].push_back(square("far square", 7, 0.5, 1.5));
  j["objects"][1]["material"] = ojson::parse(R"({"color": [0.9, 0.1, 0.1]})");
  pt::Scene s = parse(j);
  pt::Plan p = pt::make_plan(s);
  CHECK(p.object_clip[0] == pt::ObjectClip::Accept);
  CHECK(p.object_clip[1] == pt::ObjectClip::Accept);
  CHECK(p.reduced(Stage::Clip));
  CHECK(p.left_out[int(Stage::Clip)] == "Sutherland-Hodgman clipping (E13)");
  CHECK(has(p.why[int(Stage::Clip)], "E12"));
  pt::Frame a = render(s, p);
  CHECK(distinct_colours(a) == 3);
  CHECK(a.rgb == render(s, pt::make_plan(s, pt::PlanOptions{true})).rgb);
}

TEST_CASE("plan: accepted and rejected objects only: the clip stage reduced, same image") {
  ojson j = simple_scene();
  j["objects"].push_back(square("inside", 5, 1));
  j["objects"].push_back(square("behind", -5, 1));
  j["objects"].push_back(square("beyond", 20, 1));
  pt::Scene s = parse(j);
  pt::Plan p = pt::make_plan(s);
  CHECK(p.object_clip[0] == pt::ObjectClip::Accept);
  CHECK(p.object_clip[1] == pt::ObjectClip::Reject);
  CHECK(p.object_clip[2] == pt::ObjectClip::Reject);
  CHECK(p.reduced(Stage::Clip));
  pt::Frame a = render(s, p);
  CHECK(count_not(a, s.background) == 12 * 12);  // see the unlit test below for the 12 x 12
  CHECK(a.rgb == render(s, pt::make_plan(s, pt::PlanOptions{true})).rgb);
}

// ---------------------------------------------------------------------------------- (d)

namespace {

// The square at ze = 5 of half-size 1: xs = D xe/(h ze) = +-0.2 (E14), px = (xs + 1)/2 * 64
// = 25.6 .. 38.4 (E15), snapped to 1/256: 6554/256 .. 9830/256. Pixel i is covered iff
// 25.6 <= i + 1/2 < 38.4 (E17): i = 26 .. 37; the same for rows. Depth zs = F(1 - D/ze)/(F - D)
// = 10 (1 - 1/5)/9 = 8/9 (E14).
void check_square_image(const pt::Frame& f, pt::dvec3 inside, pt::dvec3 bg) {
  REQUIRE(f.width == 64);
  REQUIRE(f.height == 64);
  int wrong = 0, wrong_depth = 0;
  std::string first_wrong;
  for (int jj = 0; jj < 64; ++jj)
    for (int ii = 0; ii < 64; ++ii) {
      const bool in = ii >= 26 && ii <= 37 && jj >= 26 && jj <= 37;
      const pt::dvec3 want = in ? inside : bg;
      const pt::dvec3 got = pixel(f, ii, jj);
      const bool same = got.r == float(want.r) && got.g == float(want.g) && got.b == float(want.b);
      if (!same && ++wrong <= 5)
        first_wrong += "(" + std::to_string(ii) + ", " + std::to_string(jj) + ") ";
      const float z = f.depth[size_t(jj) * 64 + ii];
      const bool depth_ok = in ? std::abs(z - 8.0 / 9.0) < 1e-6 : z == 1.0f;
      if (!depth_ok && ++wrong_depth <= 5)
        first_wrong += "z(" + std::to_string(ii) + ", " + std::to_string(jj) + ") ";
    }
  INFO("first wrong pixels: " << first_wrong);
  CHECK(wrong == 0);
  CHECK(wrong_depth == 0);
}

ojson unlit_square_scene() {
  ojson j = simple_scene();
  ojson sq = square("square", 5, 1);
  sq["material"] = ojson::parse(R"({"color": [0.25, 0.5, 0.75]})");
  j["objects"].push_back(sq);
  return j;
}

}  // namespace

TEST_CASE("plan: an unlit scene (no lights) shows the material colours as they are") {
  pt::Scene s = parse(unlit_square_scene());
  pt::Plan p = pt::make_plan(s);
  CHECK_FALSE(p.lighting);
  CHECK(has(p.why[int(Stage::Shade)], "no lights"));
  check_square_image(render(s, p), {0.25, 0.5, 0.75}, {0.1, 0.2, 0.3});
}

TEST_CASE("plan: \"shading\": \"none\" is unlit even with lights") {
  ojson j = unlit_square_scene();
  j["shading"] = "none";
  j["lights"] = ojson::parse(R"([{"type": "ambient", "intensity": [0.5, 0.5, 0.5]},
                                  {"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}])");
  pt::Scene s = parse(j);
  pt::Plan p = pt::make_plan(s);
  CHECK_FALSE(p.lighting);
  CHECK(has(p.why[int(Stage::Shade)], "none"));
  check_square_image(render(s, p), {0.25, 0.5, 0.75}, {0.1, 0.2, 0.3});
}

TEST_CASE("plan: the same square lit (flat, E24/E25) has the colour worked out by hand") {
  // Ambient 0.5 and a point light at the eye: centroid (0, 0, 5), N = (0, 0, -1) (front face,
  // towards the eye), L = (0, 0, -1), N.L = 1; ka = 1, kd = 0.8 (defaults), ks = 0:
  // I = C (0.5 + 0.8) = (0.325, 0.65, 0.975).
  ojson j = unlit_square_scene();
  j["lights"] = ojson::parse(R"([{"type": "ambient", "intensity": [0.5, 0.5, 0.5]},
                                  {"type": "point", "position": [0, 0, 0], "intensity": [1, 1, 1]}])");
  pt::Scene s = parse(j);
  pt::Plan p = pt::make_plan(s);
  CHECK(p.lighting);
  pt::Frame f = render(s, p);
  const pt::dvec3 c = pixel(f, 30, 30);
  CHECK(c.r == doctest::Approx(0.325).epsilon(1e-6));
  CHECK(c.g == doctest::Approx(0.65).epsilon(1e-6));
  CHECK(c.b == doctest::Approx(0.975).epsilon(1e-6));
  const pt::dvec3 bg = pixel(f, 0, 0);
  CHECK(bg.r == float(0.1));
  CHECK(bg.g == float(0.2));
  CHECK(bg.b == float(0.3));
}

TEST_CASE(
    "plan: a quad lying exactly on the near plane is drawn the same by the reduced and the full plan") {
  // Found in review: the planner's bounding-box test (one matrix product) and the clipper's
  // per-polygon test (three) round differently, so a tie on the plane must be left to the
  // clipper. The quad sits at ze = D = 1 for cameras moved along the view axis: world z = C + 1.
  for (double c : {-3.0, -1.7, -0.3, 0.1, 2.9, 7.3}) {
    CAPTURE(c);
    ojson j = {
        {"pipetrace", 1},
        {"image", {{"width", 16}, {"height", 16}}},
        {"camera",
         {{"eye", {0.0, 0.0, c}}, {"target", {0.0, 0.0, c + 5}}, {"D", 1}, {"F", 10}, {"h", 1}}},
        {"shading", "none"},
        {"objects",
         {{{"vertices", {{-3, 3, c + 1}, {3, 3, c + 1}, {3, -3, c + 1}, {-3, -3, c + 1}}},
           {"faces", {{0, 1, 2, 3}}}}}}};
    pt::Scene s = parse(j);
    pt::Plan reduced = pt::make_plan(s), full = pt::make_plan(s, pt::PlanOptions{true});
    CHECK(reduced.object_clip[0] != pt::ObjectClip::Reject);
    CHECK(render(s, reduced).rgb == render(s, full).rgb);
  }
}

TEST_CASE("shade: a light exactly at the centroid gives a finite colour (E24)") {
  // Unit square at ze = 2 facing the eye, material C = (1, 1, 1), kd = 0.5, ks = 1, n = 0.
  // A point light exactly at the centroid has no direction L: the model takes L = N, so
  // N.L = 1 and R = N; V = N as well (the eye is straight in front): diffuse 0.5, specular
  // 1 * 1^0 = 1, I = 1.5 (the PNG clamps it, the Frame keeps it).
  ojson j = {
      {"pipetrace", 1},
      {"image", {{"width", 8}, {"height", 8}}},
      {"camera", {{"D", 1}, {"F", 10}, {"h", 1}}},
      {"lights", {{{"type", "point"}, {"position", {0, 0, 2}}}}},
      {"objects",
       {{{"vertices", {{-1, 1, 2}, {1, 1, 2}, {1, -1, 2}, {-1, -1, 2}}},
         {"faces", {{0, 1, 2, 3}}},
         {"material", {{"color", {1, 1, 1}}, {"ka", 0}, {"kd", 0.5}, {"ks", 1}, {"n", 0}}}}}}};
  pt::Scene s = parse(j);
  pt::Frame f = render(s, pt::make_plan(s));
  for (float v : f.rgb) CHECK(std::isfinite(v));
  CHECK(f.rgb[3 * (4 * 8 + 4)] == doctest::Approx(1.5));
}
