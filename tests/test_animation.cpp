// Keyframe animation (E5: "if this object is being animated, then the animation provides a
// time-varying transformation that takes the object into world space on a frame-by-frame
// basis"): M_local(t) = T(t) R(t) S(t) (Mn ... M1), frame f at t = f / fps.
//
// Every expected value below is worked out by hand from the keys each test writes (the working
// is in the comments), never copied from program output. Rotation matrices are built here from
// E4 entry by entry, independently of pipetrace's own rotation().
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "images.h"
#include "pipeline/stages.h"
#include "plan/plan.h"
#include "records/records.h"
#include "scene/animation.h"
#include "scene/load.h"
#include "scene/transforms.h"

using namespace pt;
using nlohmann::json;

namespace {

const std::string kLesson12 =
    std::string(PIPETRACE_SOURCE_DIR) + "/lessons/12-animation/scene.json";

// ---- matrices by hand -----------------------------------------------------------------------

// A matrix from its rows, as the lecture writes it (GLM stores columns).
dmat4 from_rows(std::initializer_list<std::initializer_list<double>> rows) {
  dmat4 m(0.0);
  int r = 0;
  for (const auto& row : rows) {
    int c = 0;
    for (double v : row) m[c++][r] = v;
    ++r;
  }
  return m;
}

double rad(double degrees) { return degrees * std::numbers::pi / 180.0; }

// E4, entry by entry.
dmat4 Rx(double d) {
  const double c = std::cos(rad(d)), s = std::sin(rad(d));
  return from_rows({{1, 0, 0, 0}, {0, c, -s, 0}, {0, s, c, 0}, {0, 0, 0, 1}});
}
dmat4 Ry(double d) {
  const double c = std::cos(rad(d)), s = std::sin(rad(d));
  return from_rows({{c, 0, s, 0}, {0, 1, 0, 0}, {-s, 0, c, 0}, {0, 0, 0, 1}});
}
dmat4 Rz(double d) {
  const double c = std::cos(rad(d)), s = std::sin(rad(d));
  return from_rows({{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}});
}
dmat4 T(double x, double y, double z) {
  return from_rows({{1, 0, 0, x}, {0, 1, 0, y}, {0, 0, 1, z}, {0, 0, 0, 1}});
}
dmat4 S(double x, double y, double z) {
  return from_rows({{x, 0, 0, 0}, {0, y, 0, 0}, {0, 0, z, 0}, {0, 0, 0, 1}});
}

bool close(const dmat4& a, const dmat4& b, double eps = 1e-12) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (std::abs(a[c][r] - b[c][r]) > eps) return false;
  return true;
}
bool close(const dvec3& a, const dvec3& b, double eps = 1e-12) { return glm::length(a - b) <= eps; }

std::string show(const dmat4& m) { return rows(m).dump(); }
std::string show(const dvec3& v) { return arr(v).dump(); }

#define CHECK_MAT(a, b) CHECK_MESSAGE(close(a, b), show(a) << " != " << show(b))
#define CHECK_VEC(a, b) CHECK_MESSAGE(close(a, b), show(a) << " != " << show(b))

// ---- scenes ---------------------------------------------------------------------------------

// The default-like camera at the origin looking down +z with up +y, so eye space = world space
// (E6), D = 1, F = 100, h = 1, a 32 x 24 image (a = 4/3). One small triangle, culling off.
ojson base_scene(double fps = 1, int last = 4) {
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 32, "height": 24 },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 100, "h": 1 },
    "objects": [
      { "name": "tri", "cull": false,
        "vertices": [[-0.1, -0.1, 0], [0, 0.1, 0], [0.1, -0.1, 0]],
        "faces": [[0, 1, 2]] }
    ]
  })");
  j["animation"] = {{"fps", fps}, {"frames", {0, last}}};
  return j;
}

ojson with_animate(ojson animate, double fps = 1, int last = 4) {
  ojson j = base_scene(fps, last);
  j["objects"][0]["animate"] = std::move(animate);
  return j;
}

Scene parse(const ojson& j) { return parse_scene(j.dump(), "anim.json", "."); }

// The object's M_local at frame f.
dmat4 local_at(const ojson& j, int f, int object = 0) {
  return scene_at_frame(parse(j), f).objects[object].local;
}

dvec3 world_point(const Scene& s, int object, dvec3 p) {
  const std::vector<dmat4> w = world_matrices(s);
  return dvec3(w[object] * dvec4(p, 1.0));
}

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.json", ".");
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not an InputError: ") + e.what() + ">";
  }
  return "<no error>";
}

// The InputError scene_at_frame raises for frame f, or a marker.
std::string frame_error_of(const ojson& j, int f) {
  try {
    scene_at_frame(parse_scene(j.dump(), "bad.json", "."), f);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not an InputError: ") + e.what() + ">";
  }
  return "<no error>";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

#define CHECK_HAS(msg, part) \
  CHECK_MESSAGE(has(msg, part), "message: " << (msg) << "\n  expected to contain: " << (part))

}  // namespace

// ---- at the keys ----------------------------------------------------------------------------

TEST_CASE("animation: at a keyframe M_anim is the key - translate, scale, rotate and all three") {
  // One track at a time, fps 1, so frame f is at t = f.
  CHECK_MAT(local_at(with_animate(
                         {{"translate",
                           {{{"t", 0}, {"value", {0, 0, 0}}}, {{"t", 2}, {"value", {1, 2, 3}}}}}}),
                     2),
            T(1, 2, 3));
  CHECK_MAT(local_at(with_animate(
                         {{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", {2, 3, 4}}}}}}),
                     1),
            S(2, 3, 4));
  CHECK_MAT(
      local_at(with_animate({{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", 0.5}}}}}),
               1),
      S(0.5, 0.5, 0.5));
  // Rotation keys about different axes; the axis need not be unit ([0, 2, 0] is y).
  const ojson rot = with_animate({{"rotate",
                                   {{{"t", 0}, {"axis", {0, 2, 0}}, {"degrees", 30}},
                                    {{"t", 1}, {"axis", {1, 0, 0}}, {"degrees", 90}},
                                    {{"t", 2}, {"axis", {0, 0, -1}}, {"degrees", 45}}}}});
  CHECK_MAT(local_at(rot, 0), Ry(30));
  CHECK_MAT(local_at(rot, 1), Rx(90));
  CHECK_MAT(local_at(rot, 2), Rz(-45));  // 45 degrees about -z is -45 about +z

  // All three at once: M_anim = T R S. With R = Ry(90) = [0 0 1; 0 1 0; -1 0 0] and
  // S = diag(2, 3, 4), R S = [0 0 4; 0 3 0; -2 0 0]; T puts (1, 2, 3) in the last column.
  const ojson all = with_animate({{"translate", {{{"t", 0}, {"value", {1, 2, 3}}}}},
                                  {"rotate", {{{"t", 0}, {"axis", {0, 1, 0}}, {"degrees", 90}}}},
                                  {"scale", {{{"t", 0}, {"value", {2, 3, 4}}}}}});
  const Scene s = scene_at_frame(parse(all), 0);
  const dmat4 want = from_rows({{0, 0, 4, 1}, {0, 3, 0, 2}, {-2, 0, 0, 3}, {0, 0, 0, 1}});
  REQUIRE(s.objects[0].state);
  CHECK_MAT(s.objects[0].state->matrix, want);
  CHECK_MAT(s.objects[0].local, want);  // no transform list: M_still = I
  CHECK_MAT(s.objects[0].still, dmat4(1.0));
  CHECK(s.objects[0].state->frame == 0);
  CHECK(s.objects[0].state->t == 0.0);
}

// ---- between the keys -----------------------------------------------------------------------

TEST_CASE("animation: linear translate and scale halfway and a quarter of the way between keys") {
  // translate [0,0,0] at t = 0 to [2,4,-6] at t = 2; fps 2, so frame 1 is t = 0.5, u = 0.25,
  // and frame 2 is t = 1, u = 0.5.
  const ojson tr = with_animate(
      {{"translate", {{{"t", 0}, {"value", {0, 0, 0}}}, {{"t", 2}, {"value", {2, 4, -6}}}}}}, 2, 4);
  CHECK_MAT(local_at(tr, 1), T(0.5, 1, -1.5));
  CHECK_MAT(local_at(tr, 2), T(1, 2, -3));
  // scale 1 (a number: uniform) to [3, 2, 5] over t 0..1, fps 2: frame 1 is u = 0.5:
  // (1 + 3) / 2 = 2, (1 + 2) / 2 = 1.5, (1 + 5) / 2 = 3.
  CHECK_MAT(
      local_at(with_animate(
                   {{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", {3, 2, 5}}}}}}, 2),
               1),
      S(2, 1.5, 3));

  // The trace's account of the translate track at frame 1.
  const Scene s = scene_at_frame(parse(tr), 1);
  const ojson& track = s.objects[0].state->tracks["translate"];
  CHECK(track["keys"] == ojson({0, 1}));
  CHECK(track["t"] == ojson({0.0, 2.0}));
  CHECK(track["u"].get<double>() == doctest::Approx(0.25));
  CHECK(track["value"] == ojson({0.5, 1.0, -1.5}));
}

TEST_CASE("animation: smooth translate is Catmull-Rom through four keys, the ends repeated") {
  // Keys at t = 0, 1, 2, 3: p0 = [0,0,0], p1 = [2,1,0], p2 = [2,3,0], p3 = [0,4,0].
  // Catmull-Rom between p1 and p2 at u: 0.5 (2 p1 + (p2 - p0) u + (2 p0 - 5 p1 + 4 p2 - p3) u^2
  // + (3 p1 - p0 - 3 p2 + p3) u^3), i.e. weights
  //   w0 = (-u + 2u^2 - u^3)/2, w1 = (2 - 5u^2 + 3u^3)/2, w2 = (u + 4u^2 - 3u^3)/2, w3 = (u^3 -
  //   u^2)/2.
  // u = 1/2: w = (-1, 9, 9, -1)/16: x = (18 + 18)/16 = 2.25 (overshoots the keys' 2: a curve,
  // not a straight line), y = (9 + 27 - 4)/16 = 2.
  // u = 1/4: w = (-0.0703125, 0.8671875, 0.2265625, -0.0234375):
  //   x = 2 (0.8671875 + 0.2265625) = 2.1875, y = 0.8671875 + 3 (0.2265625) - 4 (0.0234375)
  //   = 1.453125.
  const ojson j = with_animate({{"translate",
                                 {{{"t", 0}, {"value", {0, 0, 0}}},
                                  {{"t", 1}, {"value", {2, 1, 0}}},
                                  {{"t", 2}, {"value", {2, 3, 0}}},
                                  {{"t", 3}, {"value", {0, 4, 0}}}}},
                                {"interpolation", "smooth"}},
                               4, 12);
  CHECK_MAT(local_at(j, 6), T(2.25, 2, 0));           // t = 1.5
  CHECK_MAT(local_at(j, 5), T(2.1875, 1.453125, 0));  // t = 1.25
  // In the first segment p0 is p1 repeated: at t = 0.5, w = (-1, 9, 9, -1)/16 on (p0, p0, p1, p2):
  //   x = (0 + 0 + 18 - 2)/16 = 1, y = (9 - 3)/16 = 0.375.
  CHECK_MAT(local_at(j, 2), T(1, 0.375, 0));
  // In the last, p3 is p2 repeated: at t = 2.5 on (p1, p2, p3, p3):
  //   x = (-2 + 18 + 0 - 0)/16 = 1, y = (-1 + 27 + 36 - 4)/16 = 3.625.
  CHECK_MAT(local_at(j, 10), T(1, 3.625, 0));
  // The keys themselves are passed through.
  CHECK_MAT(local_at(j, 4), T(2, 1, 0));
  CHECK_MAT(local_at(j, 8), T(2, 3, 0));

  // Two keys, smooth: p0 = p1 and p3 = p2, so the value is p1 (w0 + w1) + p2 (w2 + w3); at
  // u = 1/2 that is the midpoint, at u = 1/4 it is 0.203125 of the way (w2 + w3 = 0.2265625 -
  // 0.0234375).
  const ojson two = with_animate(
      {{"translate", {{{"t", 0}, {"value", {0, 0, 0}}}, {{"t", 1}, {"value", {8, 0, 0}}}}},
       {"interpolation", "smooth"}},
      4);
  CHECK_MAT(local_at(two, 2), T(4, 0, 0));
  CHECK_MAT(local_at(two, 1), T(8 * 0.203125, 0, 0));
}

TEST_CASE(
    "animation: rotations are slerped - 45 degrees halfway, smoothstep eased, the short way through 0") {
  // 0 to 90 degrees about y over t 0..1, fps 4: frame 2 is u = 0.5: 45 degrees; frame 1, 22.5.
  const ojson lin = with_animate({{"rotate",
                                   {{{"t", 0}, {"axis", {0, 1, 0}}, {"degrees", 0}},
                                    {{"t", 1}, {"axis", {0, 1, 0}}, {"degrees", 90}}}}},
                                 4);
  CHECK_MAT(local_at(lin, 2), Ry(45));
  CHECK_MAT(local_at(lin, 1), Ry(22.5));
  // The track's quaternion (w, x, y, z) for 45 degrees about y: (cos 22.5, 0, sin 22.5, 0), up to
  // sign.
  {
    const Scene s = scene_at_frame(parse(lin), 2);
    const ojson& q = s.objects[0].state->tracks["rotate"]["quaternion"];
    const double dot =
        q[0].get<double>() * std::cos(rad(22.5)) + q[2].get<double>() * std::sin(rad(22.5));
    CHECK(std::abs(dot) == doctest::Approx(1.0));
    CHECK(s.objects[0].state->tracks["rotate"]["eased"] == false);
  }

  // Smooth: the slerp fraction is smoothstep(u) = u^2 (3 - 2u); smoothstep(1/4) = (1/16)(5/2)
  // = 0.15625, so 0.15625 of 90 = 14.0625 degrees. smoothstep(1/2) = 1/2: still 45.
  ojson smooth = lin;
  smooth["objects"][0]["animate"]["interpolation"] = "smooth";
  CHECK_MAT(local_at(smooth, 1), Ry(14.0625));
  CHECK_MAT(local_at(smooth, 2), Ry(45));
  CHECK_MAT(local_at(smooth, 3), Ry(90 - 14.0625));  // smoothstep(3/4) = 1 - smoothstep(1/4)
  CHECK(scene_at_frame(parse(smooth), 1).objects[0].state->tracks["rotate"]["eased"] == true);

  // 10 degrees then 350: the short way is back through 0 (20 degrees), not forward through 180
  // (340 degrees). Halfway is 0 degrees (the identity); a quarter of the way is 5 degrees.
  const ojson wrap = with_animate({{"rotate",
                                    {{{"t", 0}, {"axis", {0, 1, 0}}, {"degrees", 10}},
                                     {{"t", 1}, {"axis", {0, 1, 0}}, {"degrees", 350}}}}},
                                  4);
  CHECK_MAT(local_at(wrap, 2), dmat4(1.0));
  CHECK_MAT(local_at(wrap, 1), Ry(5));
  CHECK_MAT(local_at(wrap, 3), Ry(-5));
  CHECK_FALSE(close(local_at(wrap, 2), Ry(180)));
}

TEST_CASE(
    "animation: keys a full turn apart make no turn - the short way - so a spin needs keys under 180 degrees apart") {
  // 0 and 360 degrees are the same orientation: the short way between them is no way at all.
  const ojson full = with_animate({{"rotate",
                                    {{{"t", 0}, {"axis", {0, 1, 0}}, {"degrees", 0}},
                                     {{"t", 1}, {"axis", {0, 1, 0}}, {"degrees", 360}}}}},
                                  4);
  for (int f : {1, 2, 3}) CHECK_MAT(local_at(full, f), dmat4(1.0));
  // Keys every 120 degrees: linear, at t = 0.5 it is 60 degrees, at t = 1.5 180, at t = 2.75 330.
  const ojson spin = with_animate({{"rotate",
                                    {{{"t", 0}, {"axis", {0, 1, 0}}, {"degrees", 0}},
                                     {{"t", 1}, {"axis", {0, 1, 0}}, {"degrees", 120}},
                                     {{"t", 2}, {"axis", {0, 1, 0}}, {"degrees", 240}},
                                     {{"t", 3}, {"axis", {0, 1, 0}}, {"degrees", 360}}}}},
                                  4, 12);
  CHECK_MAT(local_at(spin, 2), Ry(60));
  CHECK_MAT(local_at(spin, 6), Ry(180));
  CHECK_MAT(local_at(spin, 11), Ry(330));
}

TEST_CASE("animation: a still render shows the first frame of animation.frames, not frame 0") {
  // frames [2, 4] at fps 4: the still is frame 2, t = 0.5; translate [0,0,0] -> [4,0,0] over t
  // 0..1: x = 2.
  ojson j = with_animate(
      {{"translate", {{{"t", 0}, {"value", {0, 0, 0}}}, {{"t", 1}, {"value", {4, 0, 0}}}}}}, 4);
  j["animation"]["frames"] = {2, 4};
  const Scene s = parse(j);
  REQUIRE(s.objects[0].state);
  CHECK(s.objects[0].state->frame == 2);
  CHECK(s.objects[0].state->t == 0.5);
  CHECK_MAT(s.objects[0].local, T(2, 0, 0));
}

TEST_CASE("animation: values are held at the first key before it and at the last after it") {
  // Keys at t = 1 and t = 2, fps 2: frames 0 and 1 (t = 0, 0.5) come before the first key,
  // frame 6 (t = 3) after the last.
  const ojson j = with_animate(
      {{"translate", {{{"t", 1}, {"value", {1, 0, 0}}}, {{"t", 2}, {"value", {3, 0, 0}}}}},
       {"rotate",
        {{{"t", 1}, {"axis", {1, 0, 0}}, {"degrees", 20}},
         {{"t", 2}, {"axis", {1, 0, 0}}, {"degrees", 60}}}},
       {"interpolation", "smooth"}},
      2, 6);
  CHECK_MAT(local_at(j, 0), T(1, 0, 0) * Rx(20));
  CHECK_MAT(local_at(j, 1), T(1, 0, 0) * Rx(20));
  CHECK_MAT(local_at(j, 6), T(3, 0, 0) * Rx(60));
  CHECK_MAT(local_at(j, 3), T(2, 0, 0) * Rx(40));  // t = 1.5, u = 1/2: smoothstep(1/2) = 1/2
  const Scene before = scene_at_frame(parse(j), 0), after = scene_at_frame(parse(j), 6);
  CHECK(before.objects[0].state->tracks["translate"]["held"] == "before the first key");
  CHECK(before.objects[0].state->tracks["translate"]["key"] == 0);
  CHECK(after.objects[0].state->tracks["rotate"]["held"] == "after the last key");
  CHECK(after.objects[0].state->tracks["rotate"]["key"] == 1);
  // One key is held for ever.
  const ojson one = with_animate({{"translate", {{{"t", 0.5}, {"value", {0, 7, 0}}}}}});
  for (int f : {0, 1, 4}) CHECK_MAT(local_at(one, f), T(0, 7, 0));
}

TEST_CASE("animation: the camera's eye and target move with their keys") {
  // eye [0,0,-4] -> [4,0,0] and target [0,0,0] -> [0,2,0] over t 0..1, fps 2: at frame 1
  // (u = 1/2) eye = [2,0,-2], target = [0,1,0], so N = (target - eye)/|.| = (-2,1,2)/3.
  ojson j = base_scene(2, 2);
  j["objects"][0]["vertices"] = ojson::parse("[[-0.1, -0.1, 5], [0, 0.1, 5], [0.1, -0.1, 5]]");
  j["camera"]["eye"] = {0, 0, -4};
  j["camera"]["target"] = {0, 0, 0};
  j["camera"]["animate"] = {
      {"eye", {{{"t", 0}, {"value", {0, 0, -4}}}, {{"t", 1}, {"value", {4, 0, 0}}}}},
      {"target", {{{"t", 0}, {"value", {0, 0, 0}}}, {{"t", 1}, {"value", {0, 2, 0}}}}}};
  const Scene s = scene_at_frame(parse(j), 1);
  CHECK_VEC(s.camera.eye, dvec3(2, 0, -2));
  CHECK_VEC(s.camera.target, dvec3(0, 1, 0));
  CHECK_VEC(view_matrix(s.camera).N, dvec3(-2, 1, 2) / 3.0);
  REQUIRE(s.camera.state);
  CHECK(s.camera.state->frame == 1);
  CHECK(s.camera.state->t == 0.5);
  CHECK(s.camera.state->tracks["eye"]["value"] == ojson({2.0, 0.0, -2.0}));
  CHECK(s.camera.state->tracks["target"]["u"].get<double>() == 0.5);
  // After the last key, held: frame 2 is t = 1, the last key.
  CHECK_VEC(scene_at_frame(parse(j), 2).camera.eye, dvec3(4, 0, 0));
  // A still render shows the first frame: the loaded scene is frame 0.
  const Scene still = parse(j);
  CHECK_VEC(still.camera.eye, dvec3(0, 0, -4));
  REQUIRE(still.camera.state);
  CHECK(still.camera.state->frame == 0);
  // The objects are not animated, and have no animation state.
  CHECK_FALSE(s.objects[0].state);
}

TEST_CASE(
    "animation: M_local = M_anim (Mn ... M1) - the keys act after the static transform list") {
  // transform: rotate_z 90, then translate [1,0,0]; animate: scale 2, translate [0,0,5].
  // Vertex (1,0,0): rotate_z 90 -> (0,1,0); translate -> (1,1,0); then M_anim = T S:
  // scale 2 -> (2,2,0), translate -> (2,2,5). (The other order would give (1,2,5).)
  ojson j = with_animate(
      {{"translate", {{{"t", 0}, {"value", {0, 0, 5}}}}}, {"scale", {{{"t", 0}, {"value", 2}}}}});
  j["objects"][0]["transform"] =
      ojson::parse(R"([{ "rotate_z": 90 }, { "translate": [1, 0, 0] }])");
  const Scene s = scene_at_frame(parse(j), 0);
  CHECK_VEC(world_point(s, 0, {1, 0, 0}), dvec3(2, 2, 5));
  CHECK_MAT(s.objects[0].still, T(1, 0, 0) * Rz(90));
  CHECK_MAT(s.objects[0].local, T(0, 0, 5) * S(2, 2, 2) * T(1, 0, 0) * Rz(90));

  // Within M_anim the order is T R S: rotate y 90, translate [1,0,0], scale 2 on (1,0,0):
  // S -> (2,0,0); Ry(90) = [0 0 1; 0 1 0; -1 0 0] -> (0,0,-2); T -> (1,0,-2).
  const ojson trs = with_animate({{"translate", {{{"t", 0}, {"value", {1, 0, 0}}}}},
                                  {"rotate", {{{"t", 0}, {"axis", {0, 1, 0}}, {"degrees", 90}}}},
                                  {"scale", {{{"t", 0}, {"value", 2}}}}});
  CHECK_VEC(world_point(scene_at_frame(parse(trs), 0), 0, {1, 0, 0}), dvec3(1, 0, -2));
}

TEST_CASE("animation: a child follows its animated parent - M_world = M_world(parent) M_local") {
  // Parent: transform scale 2; animate translate [0,0,10] -> [0,0,20] over t 0..1.
  // Child: transform translate [1,0,0]; animate rotate about y 0 -> 180 over t 0..1.
  // fps 2, frame 1: t = 0.5, parent's translate [0,0,15], child's rotation 90 degrees.
  // Child vertex (0,0,0): translate -> (1,0,0); Ry(90) -> (0,0,-1); parent scale 2 -> (0,0,-2);
  // parent translate -> (0,0,13).
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 32, "height": 24 },
    "animation": { "fps": 2, "frames": [0, 2] },
    "objects": [
      { "name": "parent",
        "transform": [{ "scale": 2 }],
        "animate": { "translate": [{ "t": 0, "value": [0, 0, 10] }, { "t": 1, "value": [0, 0, 20] }] },
        "children": [
          { "name": "child", "cull": false,
            "transform": [{ "translate": [1, 0, 0] }],
            "animate": { "rotate": [{ "t": 0, "axis": [0, 1, 0], "degrees": 0 }, { "t": 1, "axis": [0, 1, 0], "degrees": 180 }] },
            "vertices": [[0, 0, 0], [0, 0.1, 0], [0.1, 0, 0]],
            "faces": [[0, 1, 2]] }
        ] }
    ]
  })");
  const Scene s = scene_at_frame(parse(j), 1);
  REQUIRE(s.objects.size() == 2);
  CHECK(s.objects[1].parent == 0);
  CHECK_VEC(world_point(s, 1, {0, 0, 0}), dvec3(0, 0, 13));
  CHECK_MAT(world_matrices(s)[1], T(0, 0, 15) * S(2, 2, 2) * Ry(90) * T(1, 0, 0));
  // Frame 0: parent at [0,0,10], child unrotated: (0,0,0) -> (1,0,0) -> (2,0,0) -> (2,0,10).
  CHECK_VEC(world_point(scene_at_frame(parse(j), 0), 1, {0, 0, 0}), dvec3(2, 0, 10));
}

// ---- the near plane and the planner, frame by frame -----------------------------------------

namespace {

// The clip stage's record of polygon `id` at frame f, with the plan made for that frame.
struct ClipAt {
  ObjectClip decision;
  ojson record;
};
ClipAt clip_at(const Scene& scene, int f, uint32_t id, uint32_t object) {
  const Scene at = scene_at_frame(scene, f);
  const Plan plan = make_plan(at);
  const WorldOut world = world_stage(at, plan, nullptr);
  const EyeOut eye = eye_stage(at, world);
  const CullOut cull = cull_stage(at, world, eye, nullptr);
  TraceFilter filter;
  StageLog log(Stage::Clip, filter, "unused-trace-dir");
  ClipWitness seen{filter};
  clip_stage(at, plan, world, eye, cull, &seen);
  record_clip(plan, world, eye, seen, log);
  ClipAt r{plan.object_clip[object], ojson()};
  const ojson file = log.to_json();
  for (const ojson& rec : file["records"])
    if (rec["polygon"] == id) r.record = rec;
  return r;
}

bool names_plane(const ojson& record, const std::string& plane) {
  if (!record.contains("planes")) return false;
  for (const ojson& p : record["planes"])
    if (p["plane"] == plane) return true;
  return false;
}

}  // namespace

TEST_CASE(
    "animation: a triangle flying through the near plane is clipped in exactly the frames it straddles ze = D") {
  // Triangle corners (model) z = -0.5, 0, +0.5 (x, y within 0.1 of the axis); translate z from
  // 3.25 at t = 0 to -0.75 at t = 1, fps 8: frame f is u = f/8, z = 3.25 - 4 f/8 = 3.25 - f/2.
  // Eye space = world space, so the corners' ze are 2.75 - f/2, 3.25 - f/2, 3.75 - f/2; D = 1.
  //   f 0..3: smallest ze 2.75, 2.25, 1.75, 1.25 >= 1: all in front (and |x|, |y| <= 0.1 are far
  //           inside the sides, |x| <= 4/3 ze, |y| <= ze): accepted whole.
  //   f 4: 0.75, 1.25, 1.75 - straddles.  f 5: 0.25, 0.75, 1.25 - straddles.
  //   f 6..8: largest ze 0.75, 0.25, -0.25 < 1: all behind the near plane: rejected.
  // The planner sees the same through the bounding box (z +-0.5, the same ze range).
  ojson j = base_scene(8, 8);
  j["objects"][0]["vertices"] = ojson::parse("[[-0.1, -0.1, -0.5], [0, 0.1, 0], [0.1, -0.1, 0.5]]");
  j["objects"][0]["animate"] = {
      {"translate", {{{"t", 0}, {"value", {0, 0, 3.25}}}, {{"t", 1}, {"value", {0, 0, -0.75}}}}}};
  const Scene scene = parse(j);
  const double D = 1.0;
  std::set<int> straddling;
  for (int f = 0; f <= 8; ++f) {
    CAPTURE(f);
    // the corners' smallest and largest ze
    const double lo = -0.5 + 3.25 - f / 2.0, hi = 0.5 + 3.25 - f / 2.0;
    const ClipAt c = clip_at(scene, f, 0, 0);
    if (lo < D && hi > D) {
      straddling.insert(f);
      CHECK(c.decision == ObjectClip::Clip);
      CHECK(c.record["verdict"] == "clipped");
      REQUIRE(c.record.contains("planes"));
      REQUIRE(c.record["planes"].size() == 1);  // the near plane only
      CHECK(c.record["planes"][0]["plane"] == "near");
    } else if (lo >= D) {
      CHECK(c.decision == ObjectClip::Accept);
      CHECK(c.record["verdict"] == "accept");
      CHECK_FALSE(names_plane(c.record, "near"));
    } else {
      CHECK(c.decision == ObjectClip::Reject);
      CHECK(c.record["verdict"] == "reject");
      CHECK(c.record["by"] == "object");
    }
  }
  CHECK(straddling == std::set<int>{4, 5});

  // Where the edges cross: E10 here gives z = F/(F-1) (ze - 1), so the near boundary value is
  // proportional to ze - 1 and t = (ze_in - 1) / (ze_in - ze_out), from the inside corner.
  //   f 4: ze = (0.75, 1.25, 1.75): edge 1 -> 0: 0.25/0.5 = 0.5; edge 2 -> 0: 0.75/1 = 0.75.
  //   f 5: ze = (0.25, 0.75, 1.25): edge 2 -> 1: 0.25/0.5 = 0.5; edge 2 -> 0: 0.25/1 = 0.25.
  const ojson c4 = clip_at(scene, 4, 0, 0).record["planes"][0]["crossings"];
  REQUIRE(c4.size() == 2);
  CHECK(c4[0]["edge"] == ojson({1, 0}));
  CHECK(c4[0]["t"].get<double>() == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(c4[1]["edge"] == ojson({2, 0}));
  CHECK(c4[1]["t"].get<double>() == doctest::Approx(0.75).epsilon(1e-12));
  const ojson c5 = clip_at(scene, 5, 0, 0).record["planes"][0]["crossings"];
  REQUIRE(c5.size() == 2);
  CHECK(c5[0]["edge"] == ojson({2, 1}));
  CHECK(c5[0]["t"].get<double>() == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(c5[1]["edge"] == ojson({2, 0}));
  CHECK(c5[1]["t"].get<double>() == doctest::Approx(0.25).epsilon(1e-12));
}

TEST_CASE(
    "animation: lesson 12's sail meets the near plane in frames 6 and 7 and is behind it in frame 8") {
  // The sail's corners (-0.5,-0.4,-0.6), (0,0.5,0), (0.5,-0.4,0.6) are translated by
  // [0.4, 0, -5 t/2] (keys [0.4,0,0] at t 0, [0.4,0,-5] at t 2), fps 4: z = -0.625 f. The eye is
  // at [0,0,-5] looking down +z, so ze = z_world + 5: corners 4.4 - 0.625 f, 5 - 0.625 f, 5.6 -
  // 0.625 f.
  //   f 5: 1.275, 1.875, 2.475: all in front of D = 1.
  //   f 6: 0.65, 1.25, 1.85 and f 7: 0.025, 0.625, 1.225: straddle ze = 1.
  //   f 8: -0.6, 0, 0.6: all behind.
  // The sail is polygon 6 (the cube's six faces come first) of object 1.
  const Scene lesson = load_scene(kLesson12);
  for (int f = 0; f <= 8; ++f) {
    CAPTURE(f);
    const ClipAt c = clip_at(lesson, f, 6, 1);
    const double lo = 4.4 - 0.625 * f, hi = 5.6 - 0.625 * f;
    CHECK(names_plane(c.record, "near") == (lo < 1 && hi > 1));
  }
  CHECK(clip_at(lesson, 6, 6, 1).record["verdict"] == "clipped");
  CHECK(clip_at(lesson, 7, 6, 1).record["verdict"] == "clipped away");
  const ClipAt f8 = clip_at(lesson, 8, 6, 1);
  CHECK(f8.decision == ObjectClip::Reject);
  CHECK(f8.record["verdict"] == "reject");
  CHECK(f8.record["by"] == "object");
}

TEST_CASE(
    "animation: the planner decides afresh each frame - an object leaving the frustum is rejected in that frame only") {
  // A triangle (|x|, |y| <= 0.1) at z = 5 moves x 0 -> 10 -> 0 over keys t 0, 1, 2, fps 2:
  // x = 0, 5, 10, 5, 0 at frames 0..4. E10: x_clip = xe / a = 0.75 xe, w = ze = 5; the right
  // boundary w - x_clip: at x = 10, 5 - 0.75 (9.9) = -2.425 < 0 for every corner: rejected;
  // at x = 5, 5 - 0.75 (5.1) = 1.175 > 0: inside. A second, still triangle stays at the centre.
  ojson j = base_scene(2, 4);
  j["objects"][0]["vertices"] = ojson::parse("[[-0.1, -0.1, 0], [0, 0.1, 0], [0.1, -0.1, 0]]");
  j["objects"][0]["animate"] = {{"translate",
                                 {{{"t", 0}, {"value", {0, 0, 5}}},
                                  {{"t", 1}, {"value", {10, 0, 5}}},
                                  {{"t", 2}, {"value", {0, 0, 5}}}}}};
  j["objects"].push_back(ojson::parse(R"({ "name": "still", "cull": false,
      "vertices": [[-0.1, -0.1, 5], [0, 0.1, 5], [0.1, -0.1, 5]], "faces": [[0, 1, 2]] })"));
  const Scene scene = parse(j);
  CHECK(make_plan(scene).object_clip[0] == ObjectClip::Accept);  // the still scene is frame 0
  for (int f = 0; f <= 4; ++f) {
    CAPTURE(f);
    const Plan plan = make_plan(scene_at_frame(scene, f));
    CHECK(plan.object_clip[0] == (f == 2 ? ObjectClip::Reject : ObjectClip::Accept));
    CHECK(plan.object_clip[1] == ObjectClip::Accept);
  }
}

// ---- errors ---------------------------------------------------------------------------------

TEST_CASE("animation: bad keys are refused naming the file, the JSON path and the fix") {
  auto anim = [](ojson animate) { return with_animate(std::move(animate)).dump(); };
  std::string e = error_of(
      anim({{"translate", {{{"t", 1}, {"value", {0, 0, 0}}}, {{"t", 1}, {"value", {1, 0, 0}}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.translate[1].t:");
  CHECK_HAS(e, "increasing time");
  e = error_of(anim({{"rotate",
                      {{{"t", 2}, {"axis", {0, 1, 0}}, {"degrees", 0}},
                       {{"t", 1}, {"axis", {0, 1, 0}}, {"degrees", 9}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.rotate[1].t:");
  CHECK_HAS(e, "increasing time");
  e = error_of(anim({{"scale", ojson::array()}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.scale:");
  CHECK_HAS(e, "at least one key");
  e = error_of(anim({{"rotate", ojson::array()}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.rotate:");
  CHECK_HAS(e, "at least one key");
  e = error_of(anim({{"rotate", {{{"t", 0}, {"axis", {0, 0, 0}}, {"degrees", 30}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.rotate[0].axis:");
  CHECK_HAS(e, "non-zero");
  e = error_of(anim({{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", {1, 0, 1}}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.scale[1].value:");
  CHECK_HAS(e, "non-zero");
  e = error_of(anim({{"scale", {{{"t", 0}, {"value", 0}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.scale[0].value:");
  e = error_of(anim({{"translate", {{{"t", 0}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.translate[0]:");
  CHECK_HAS(e, "\"value\"");
  e = error_of(anim({{"translate", {{{"t", 0}, {"value", {0, 0}}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.translate[0].value:");
  CHECK_HAS(e, "3 numbers");
  e = error_of(anim({{"scales", {{{"t", 0}, {"value", 1}}}}}));
  CHECK_HAS(e, "bad.json: objects[0].animate:");
  CHECK_HAS(e, "did you mean \"scale\"");
  e = error_of(
      anim({{"translate", {{{"t", 0}, {"value", {0, 0, 0}}}}}, {"interpolation", "cubic"}}));
  CHECK_HAS(e, "bad.json: objects[0].animate.interpolation:");
  CHECK_HAS(e, "\"linear\", \"smooth\"");
  // The camera's keys are read the same way.
  ojson cam = base_scene();
  cam["camera"]["animate"] = {{"eye", ojson::array()}};
  CHECK_HAS(error_of(cam.dump()), "bad.json: camera.animate.eye:");
  cam["camera"]["animate"] = {{"up", {{{"t", 0}, {"value", {0, 1, 0}}}}}};
  CHECK_HAS(error_of(cam.dump()), "bad.json: camera.animate: unknown key \"up\"");
}

TEST_CASE("animation: bad animation frames and fps are refused") {
  auto with_animation = [](ojson a) {
    ojson j = base_scene();
    j["animation"] = std::move(a);
    return j.dump();
  };
  std::string e = error_of(with_animation({{"frames", {5}}}));
  CHECK_HAS(e, "bad.json: animation.frames:");
  CHECK_HAS(e, "[first, last]");
  e = error_of(with_animation({{"frames", {3, 1}}}));  // the last before the first
  CHECK_HAS(e, "bad.json: animation.frames[1]:");
  CHECK_HAS(e, "expected 3 to");
  e = error_of(with_animation({{"frames", {0.5, 2}}}));
  CHECK_HAS(e, "bad.json: animation.frames[0]:");
  CHECK_HAS(e, "whole number");
  e = error_of(with_animation({{"frames", {-1, 2}}}));
  CHECK_HAS(e, "bad.json: animation.frames[0]:");
  e = error_of(with_animation({{"frames", "0:4"}}));
  CHECK_HAS(e, "bad.json: animation.frames:");
  e = error_of(with_animation({{"fps", 0}}));
  CHECK_HAS(e, "bad.json: animation.fps:");
  CHECK_HAS(e, "frames per second");
  e = error_of(with_animation({{"fsp", 24}}));
  CHECK_HAS(e, "did you mean \"fps\"");
}

TEST_CASE(
    "animation: a scale interpolated through 0 is refused at the frame where it is 0, naming the frame") {
  // Uniform scale 1 at t = 0 to -1 at t = 1, fps 4: 1 - 2u, which is 0 at u = 1/2, frame 2.
  const ojson j =
      with_animate({{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", -1}}}}}, 4);
  // 0.5, -0.5: drawn (mirrored)
  for (int f : {0, 1, 3, 4}) CHECK(frame_error_of(j, f) == "<no error>");
  const std::string e = frame_error_of(j, 2);
  CHECK_HAS(e, "bad.json");
  CHECK_HAS(e, "frame 2");
  CHECK_HAS(e, "t = 0.5");
  // One axis only, through 0 at frame 2 as well: [1,1,1] -> [1,-1,1].
  const ojson axis =
      with_animate({{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", {1, -1, 1}}}}}}, 4);
  CHECK_HAS(frame_error_of(axis, 2), "frame 2");
}

TEST_CASE(
    "animation: the error for a scale through 0 names the animate.scale keys, not the transform list") {
  // This object has no transform list: the animate.scale keys are at fault, and the message
  // must say so rather than blame "objects[0].transform".
  const ojson j =
      with_animate({{"scale", {{{"t", 0}, {"value", 1}}, {{"t", 1}, {"value", -1}}}}}, 4);
  const std::string e = frame_error_of(j, 2);
  CHECK_HAS(e, "objects[0].animate.scale");
}

TEST_CASE(
    "animation: the camera's eye reaching its target at some frame is refused, naming the frame") {
  // eye [0,0,-2] -> [0,0,2] over t 0..1, fps 4, target [0,0,0]: the eye is at the target at u =
  // 1/2, frame 2.
  ojson j = base_scene(4, 4);
  j["objects"][0]["vertices"] = ojson::parse("[[-0.1, -0.1, 5], [0, 0.1, 5], [0.1, -0.1, 5]]");
  j["camera"]["eye"] = {0, 0, -2};
  j["camera"]["target"] = {0, 0, 0};
  j["camera"]["animate"] = {
      {"eye", {{{"t", 0}, {"value", {0, 0, -2}}}, {{"t", 1}, {"value", {0, 0, 2}}}}}};
  CHECK(frame_error_of(j, 1) == "<no error>");
  const std::string e = frame_error_of(j, 2);
  CHECK_HAS(e, "bad.json");
  CHECK_HAS(e, "frame 2");
  CHECK_HAS(e, "camera.animate");
  CHECK_HAS(e, "eye reaches the target");
  // Keys that start on the target are refused when the scene is read (the still shows frame 0).
  j["camera"]["animate"]["eye"][0]["t"] = 0.5;
  j["camera"]["animate"]["eye"][1]["t"] = 1;
  j["camera"]["animate"]["eye"][0]["value"] = {0, 0, 0};
  CHECK_HAS(error_of(j.dump()), "frame 0");
}

// ---- the command line -----------------------------------------------------------------------

namespace {

std::string write_scene(const Scratch& dir, const std::string& name, const ojson& j) {
  const std::string path = dir / name;
  std::ofstream(path) << j.dump(2);
  return path;
}

// A white square of side 2 at z = 5 (shading none, so white on black), moving x from -3 at t = 0
// to 3 at t = 3, fps 1: its centre cx = -3, -1, 1, 3 at frames 0..3. Camera at the origin down
// +z, h = D = 1, 32 x 24 (a = 4/3). E10, E14, E15: pixel x = 16 (1 + 0.75 xe / 5) = 16 + 2.4 xe,
// y = 12 (1 - ye / 5) = 12 - 2.4 ye. The square covers x in [16 + 2.4 (cx - 1), 16 + 2.4 (cx + 1)]:
// [6.4, 11.2], [11.2, 16], [16, 20.8], [20.8, 25.6] - columns 6-10, 11-15, 16-20, 21-25 - and
// y in [9.6, 14.4], rows 10-13. Columns 8, 13, 18, 23 are the middles, row 12.
ojson moving_square() {
  return ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 32, "height": 24, "background": [0, 0, 0] },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 100, "h": 1 },
    "animation": { "fps": 1, "frames": [0, 3] },
    "shading": "none",
    "objects": [
      { "name": "square", "cull": false, "material": { "color": [1, 1, 1] },
        "vertices": [[-1, -1, 0], [-1, 1, 0], [1, 1, 0], [1, -1, 0]],
        "faces": [[0, 1, 2, 3]],
        "animate": { "translate": [{ "t": 0, "value": [-3, 0, 5] }, { "t": 3, "value": [3, 0, 5] }] } }
    ]
  })");
}
const int kMiddle[4] = {8, 13, 18, 23};

// The red channel of pixel (i, j) of an 8-bit RGB image.
int red(const std::vector<unsigned char>& px, int w, int i, int j) {
  return px[(size_t(j) * w + i) * 3];
}

std::vector<unsigned char> read_png(const std::string& path, int& w, int& h) {
  pt::ImageFormat f;
  std::vector<unsigned char> px = pt::test::read_image<unsigned char>(path, f, 3);
  w = f.width, h = f.height;
  return px;
}

// The lesson-style trace scene: the triangle leaving the frustum at frame 2 (as in the planner
// test above), a still one, and the camera's target moving along the view direction (the view
// is unchanged, so the verdicts are too): target z = 1 + t/2 = 1 + f/4 over t 0..2, fps 2.
ojson leaving_scene() {
  ojson j = base_scene(2, 4);
  j["objects"][0]["animate"] = {{"translate",
                                 {{{"t", 0}, {"value", {0, 0, 5}}},
                                  {{"t", 1}, {"value", {10, 0, 5}}},
                                  {{"t", 2}, {"value", {0, 0, 5}}}}}};
  j["objects"].push_back(ojson::parse(R"({ "name": "still", "cull": false,
      "vertices": [[-0.1, -0.1, 5], [0, 0.1, 5], [0.1, -0.1, 5]], "faces": [[0, 1, 2]] })"));
  j["camera"]["animate"] = {
      {"target", {{{"t", 0}, {"value", {0, 0, 1}}}, {{"t", 2}, {"value", {0, 0, 2}}}}}};
  return j;
}

}  // namespace

TEST_CASE("animation: render --frames 0:3 writes a PNG per frame, a 4-frame GIF and frames.json") {
  Scratch dir("anim-render");
  const std::string scene = write_scene(dir, "square.json", moving_square());
  const Run r =
      pipetrace("render " + quote(scene) + " -o " + quote(dir / "out") + " --frames 0:3", dir);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  for (int f = 0; f < 4; ++f) {
    CAPTURE(f);
    char name[32];
    std::snprintf(name, sizeof name, "frame-%04d.png", f);
    int w = 0, h = 0;
    const std::vector<unsigned char> px = read_png(dir / ("out/" + std::string(name)), w, h);
    REQUIRE(w == 32);
    REQUIRE(h == 24);
    // the square is where frame f puts it
    for (int g = 0; g < 4; ++g) CHECK(red(px, w, kMiddle[g], 12) == (g == f ? 255 : 0));
    CHECK(red(px, w, kMiddle[f], 10) == 255);
    CHECK(red(px, w, kMiddle[f], 9) == 0);  // rows 10-13 only
    CHECK(red(px, w, kMiddle[f], 14) == 0);
  }
  CHECK_FALSE(fs::exists(dir / "out/frame-0004.png"));
  CHECK_FALSE(fs::exists(dir / "out/colour.png"));

  // The GIF: 4 subimages, in frame order.
  const auto gif = pt::test::read_subimages<unsigned char>(dir / "out/animation.gif");
  for (size_t k = 0; k < gif.size() && k < 4; ++k) {
    CAPTURE(k);
    const pt::ImageFormat& spec = gif[k].format;
    const std::vector<unsigned char>& px = gif[k].px;
    REQUIRE(spec.width == 32);
    REQUIRE(spec.height == 24);
    for (size_t g = 0; g < 4; ++g)
      CHECK((px[(size_t(12) * 32 + kMiddle[g]) * spec.channels] > 128) == (g == k));
  }
  CHECK(gif.size() == 4);

  const json frames = read_json(dir / "out/frames.json");
  CHECK(frames["pipetrace_frames"] == 1);
  CHECK(frames["fps"] == 1.0);
  CHECK(frames["animation"] == "animation.gif");
  REQUIRE(frames["frames"].size() == 4);
  for (int f = 0; f < 4; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%04d.png", f);
    CHECK(frames["frames"][f]["frame"] == f);
    CHECK(frames["frames"][f]["t"].get<double>() == double(f));
    CHECK(frames["frames"][f]["image"] == name);
  }
}

TEST_CASE(
    "animation: trace --frames writes animation.json and a complete trace per frame, with M(t) in it") {
  Scratch dir("anim-trace");
  const std::string scene = write_scene(dir, "leaving.json", leaving_scene());
  const Run r =
      pipetrace("trace " + quote(scene) + " -o " + quote(dir / "out") + " --frames 0:4", dir);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const json a = read_json(dir / "out/animation.json");
  CHECK(a["pipetrace_animation"] == 1);
  CHECK(a["scene_file"] == "leaving.json");
  CHECK(a["fps"] == 2.0);
  REQUIRE(a["frames"].size() == 5);
  for (int f = 0; f <= 4; ++f) {
    CAPTURE(f);
    char name[32];
    std::snprintf(name, sizeof name, "frame-%04d", f);
    const json& e = a["frames"][f];
    CHECK(e["frame"] == f);
    CHECK(e["t"].get<double>() == f / 2.0);
    CHECK(e["trace"] == name);
    // Leaves the frustum at frame 2 only (worked out in the planner test above).
    CHECK(e["objects"] == json({f == 2 ? "reject" : "accept", "accept"}));

    const std::string sub = dir / ("out/" + std::string(name));
    REQUIRE(fs::exists(sub + "/trace.json"));  // written last: the frame's trace is complete
    const json manifest = read_json(sub + "/trace.json");
    for (const json& st : manifest["stages"])
      if (st["traced"] == true)
        CHECK_MESSAGE(fs::exists(sub + "/" + st["file"].get<std::string>()), st["file"]);
    CHECK(manifest["plan"]["objects"][0]["clip"] == (f == 2 ? "reject" : "accept"));
    for (const char* img : {"colour.png", "depth.exr", "depth.png"})
      CHECK(fs::exists(sub + "/" + img));

    const json world = read_json(sub + "/01-world.json");
    const json& anim = world["objects"][0]["animation"];
    CHECK(anim["frame"] == f);
    CHECK(anim["t"].get<double>() == f / 2.0);
    // x = 0, 5, 10, 5, 0: M_anim's top row ends in x.
    const double x[5] = {0, 5, 10, 5, 0};
    CHECK(anim["M_anim"][0][3].get<double>() == doctest::Approx(x[f]));
    CHECK(world["objects"][0]["M_local"][0][3].get<double>() == doctest::Approx(x[f]));
    CHECK_FALSE(world["objects"][1].contains("animation"));  // the still one

    const json eye = read_json(sub + "/02-eye.json");
    REQUIRE(eye.contains("animation"));
    CHECK(eye["animation"]["frame"] == f);
    CHECK(eye["animation"]["tracks"]["target"]["value"][2].get<double>() ==
          doctest::Approx(1 + f / 4.0));
    CHECK_FALSE(eye["animation"]["tracks"].contains("eye"));
  }
  // At t = 0 the first key is held; at t = 2, the last.
  CHECK(read_json(dir / "out/frame-0000/02-eye.json")["animation"]["tracks"]["target"]["held"] ==
        "before the first key");
  CHECK(read_json(dir / "out/frame-0004/02-eye.json")["animation"]["tracks"]["target"]["held"] ==
        "after the last key");
  CHECK(read_json(dir / "out/frame-0002/02-eye.json")["animation"]["tracks"]["target"]["u"]
            .get<double>() == 0.5);
  // The frame's own 01-world.json and the planner agree: frame 2's clip stage rejects object 0's
  // polygon.
  const json clip2 = read_json(dir / "out/frame-0002/04-clip.json");
  CHECK(clip2["records"][0]["verdict"] == "reject");
  CHECK(clip2["records"][0]["by"] == "object");
}

TEST_CASE("animation: a second --frames run into the same folder replaces the first") {
  Scratch dir("anim-again");
  const std::string scene = write_scene(dir, "leaving.json", leaving_scene());
  const std::string out = dir / "out";
  REQUIRE(pipetrace("trace " + quote(scene) + " -o " + quote(out) + " --frames 0:4", dir).code ==
          0);
  const Run again = pipetrace("trace " + quote(scene) + " -o " + quote(out) + " --frames 1:2", dir);
  REQUIRE_MESSAGE(again.code == 0, again.err);
  CHECK_FALSE(fs::exists(out + "/frame-0000"));
  CHECK_FALSE(fs::exists(out + "/frame-0003"));
  CHECK(fs::exists(out + "/frame-0001/trace.json"));
  CHECK(fs::exists(out + "/frame-0002/trace.json"));
  CHECK(read_json(out + "/animation.json")["frames"].size() == 2);
  // A render into it replaces the traces too: everything there is pipetrace's own.
  const Run render =
      pipetrace("render " + quote(scene) + " -o " + quote(out) + " --frames 0:1", dir);
  REQUIRE_MESSAGE(render.code == 0, render.err);
  CHECK_FALSE(fs::exists(out + "/animation.json"));
  CHECK_FALSE(fs::exists(out + "/frame-0002"));
  CHECK(fs::exists(out + "/frame-0001.png"));
  CHECK(fs::exists(out + "/frames.json"));
  // A still trace into it replaces the frames.
  const Run still = pipetrace("trace " + quote(scene) + " -o " + quote(out), dir);
  REQUIRE_MESSAGE(still.code == 0, still.err);
  CHECK_FALSE(fs::exists(out + "/frame-0000.png"));
  CHECK_FALSE(fs::exists(out + "/animation.gif"));
  CHECK(fs::exists(out + "/trace.json"));
  // Someone else's file at the top makes it not ours: refused, and left as it is.
  std::ofstream(out + "/notes.txt") << "mine";
  const Run refused =
      pipetrace("trace " + quote(scene) + " -o " + quote(out) + " --frames 0:1", dir);
  CHECK(refused.code == 1);
  CHECK_HAS(refused.err, "notes.txt");
  CHECK(fs::exists(out + "/trace.json"));
  CHECK(slurp(out + "/notes.txt") == "mine");
}

TEST_CASE(
    "animation: someone's file inside a frame-NNNN folder is not taken for pipetrace output") {
  // A folder named frame-NNNN is pipetrace's only if everything in it is (src/cli/output.cpp);
  // otherwise the whole output is left alone, the student's file with it.
  Scratch dir("anim-foreign");
  const std::string scene = write_scene(dir, "leaving.json", leaving_scene());
  const std::string out = dir / "out";
  REQUIRE(pipetrace("trace " + quote(scene) + " -o " + quote(out) + " --frames 0:1", dir).code ==
          0);
  std::ofstream(out + "/frame-0001/my-notes.txt") << "mine";
  const Run r = pipetrace("trace " + quote(scene) + " -o " + quote(out) + " --frames 0:1", dir);
  CHECK(r.code == 1);
  CHECK(fs::exists(out + "/frame-0001/my-notes.txt"));
}

TEST_CASE(
    "animation: --frames is refused on a still scene, backwards, malformed, or too many - and nothing is written") {
  Scratch dir("anim-cli-errors");
  ojson still = moving_square();
  still.erase("animation");
  still["objects"][0].erase("animate");
  const std::string still_scene = write_scene(dir, "still.json", still);
  const std::string scene = write_scene(dir, "square.json", moving_square());
  const std::string out = dir / "out";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"render " + quote(still_scene) + " -o " + quote(out) + " --frames 0:3", "nothing animated"},
      {"trace " + quote(still_scene) + " -o " + quote(out) + " --frames all", "nothing animated"},
      {"render " + quote(scene) + " -o " + quote(out) + " --frames 3:1",
       "the last frame comes before the first"},
      {"trace " + quote(scene) + " -o " + quote(out) + " --frames 3", "expected A:B"},
      {"trace " + quote(scene) + " -o " + quote(out) + " --frames x:2",
       "\"x\" is not a frame number"},
      {"trace " + quote(scene) + " -o " + quote(out) + " --frames 0:1000",
       "1001 frames is more than 1000"},
      {"render " + quote(scene) + " -o " + quote(out) + " --frames 0:10000",
       "10001 frames is more than 10000"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run r = pipetrace(c.args, dir);
    CHECK(r.code == 1);
    CHECK_HAS(r.err, "--frames");
    CHECK_HAS(r.err, c.message);
    CHECK_FALSE(fs::exists(out));
  }
  // "nothing animated" names the scene file.
  CHECK_HAS(
      pipetrace("render " + quote(still_scene) + " -o " + quote(out) + " --frames 0:3", dir).err,
      "still.json");
}

TEST_CASE("animation: --frames 0:2147483647 is refused with the true number of frames") {
  // 2147483648 frames: the count must be computed without int overflow (src/cli/frames.cpp).
  Scratch dir("anim-cli-overflow");
  const std::string scene = write_scene(dir, "square.json", moving_square());
  const Run r = pipetrace(
      "render " + quote(scene) + " -o " + quote(dir / "out") + " --frames 0:2147483647", dir);
  CHECK(r.code == 1);
  CHECK_HAS(r.err, "2147483648 frames is more than 10000");
  CHECK_FALSE(has(r.err, "-2147483648"));
}

TEST_CASE("animation: render --frames stops at a frame the keys make impossible, naming it") {
  // The scale of the moving square goes 1 -> -1 over t 0..2, fps 1: 0 at frame 1.
  Scratch dir("anim-cli-zero");
  ojson j = moving_square();
  j["objects"][0]["animate"]["scale"] =
      ojson::parse(R"([{ "t": 0, "value": 1 }, { "t": 2, "value": -1 }])");
  const std::string scene = write_scene(dir, "flat.json", j);
  const Run r =
      pipetrace("render " + quote(scene) + " -o " + quote(dir / "out") + " --frames 0:3", dir);
  CHECK(r.code == 1);
  CHECK_HAS(r.err, "flat.json");
  CHECK_HAS(r.err, "frame 1");
}

TEST_CASE(
    "animation: trace --frames all on lesson 12 traces frames 0 to 8, its clip verdicts as the lesson says") {
  Scratch dir("anim-lesson");
  const Run r =
      pipetrace("trace " + quote(kLesson12) + " -o " + quote(dir / "out") + " --frames all", dir);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const json a = read_json(dir / "out/animation.json");
  REQUIRE(a["frames"].size() == 9);
  CHECK(a["fps"] == 4.0);
  // The planner's box for the sail (object 1): x in [-0.1, 0.9], y in [-0.4, 0.5], ze in
  // [4.4, 5.6] - 0.625 f (see the test above). E10 with h = 0.5, D = 1, a = 4/3: w = 0.5 ze,
  // x_clip = 0.75 x. Right boundary at the corner x = 0.9 nearest the eye: 0.5 ze_min - 0.675,
  //   f 4: ze_min 1.9: 0.275 > 0 (and top, 0.95 - 0.5 > 0): every corner inside: accept;
  //   f 5: ze_min 1.275: -0.0375 < 0, other corners inside: clip; f 6, 7 straddle the near plane:
  //   clip; f 8: ze_max 0.6 < D: every corner behind the near plane: reject.
  for (int f = 0; f <= 8; ++f) {
    CAPTURE(f);
    CHECK(a["frames"][f]["objects"][1] == (f <= 4 ? "accept" : f <= 7 ? "clip" : "reject"));
  }
  auto sail = [&](int f) {
    char name[40];
    std::snprintf(name, sizeof name, "out/frame-%04d/04-clip.json", f);
    const json file = read_json(dir / name);
    for (const json& rec : file["records"])
      if (rec["polygon"] == 6) return rec;
    return json();
  };
  CHECK(sail(6)["verdict"] == "clipped");
  CHECK(sail(7)["verdict"] == "clipped away");
  CHECK(sail(8)["verdict"] == "reject");
}
