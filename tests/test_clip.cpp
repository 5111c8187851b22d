// Visibility and clipping: the backface test (E9), the clip volume (E11), trivial accept and
// reject (E12) and Sutherland-Hodgman in homogeneous coordinates (E13).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "base/boundaries.h"
#include "pipeline/stages.h"
#include "plan/plan.h"
#include "records/records.h"
#include "scene/load.h"
#include "scene/transforms.h"

using namespace pt;

namespace {

// ---- E9 helpers ------------------------------------------------------------------------------

std::vector<uint32_t> visible_faces(const std::string& json) {
  const Scene s = parse_scene(json, "test.json", ".");
  const Plan plan = make_plan(s);
  const WorldOut world = world_stage(s, plan, nullptr);
  const EyeOut eye = eye_stage(s, world);
  return cull_stage(s, world, eye, nullptr).visible;
}

// A triangle at ze = 5 in front of the default camera (eye 0, looking down +z, up +y, so eye space
// = world space). Face 0 is (0,1,5) -> (1,-1,5) -> (-1,-1,5): top, bottom right, bottom left:
// clockwise as the viewer sees it. Np = (1,-2,0) x (-1,-2,0) = (0,0,-4), V = -P0 = (0,-1,-5),
// Np.V = 20 > 0: visible. Face 1 is the same triangle reversed: Np = (0,0,4), Np.V = -20: culled.
std::string two_sided_triangle(const std::string& scene_keys, const std::string& object_keys) {
  return R"({"pipetrace": 1, )" + scene_keys + R"("objects": [{)" + object_keys +
         R"("vertices": [[0, 1, 5], [1, -1, 5], [-1, -1, 5]], "faces": [[0, 1, 2], [0, 2, 1]]}]})";
}

// The lesson's cube: every face clockwise seen from outside.
//   0 [0,3,2,1] z = -1    1 [4,5,6,7] z = +1    2 [0,4,7,3] x = -1
//   3 [1,2,6,5] x = +1    4 [3,7,6,2] y = +1    5 [0,1,5,4] y = -1
std::string cube(const std::string& transform) {
  return R"({"pipetrace": 1, "objects": [{"transform": )" + transform + R"(,
      "vertices": [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                   [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
      "faces": [[0, 3, 2, 1], [4, 5, 6, 7], [0, 4, 7, 3], [1, 2, 6, 5], [3, 7, 6, 2], [0, 1, 5, 4]]}]})";
}

// ---- E10-E13 helpers -------------------------------------------------------------------------

// The clipping tests use D = 1, F = 2, h = 1, a square image (a = 1), so E10 is
//   x = xe, y = ye, z = hF ze/(D(F-D)) - hF/(F-D) = 2 ze - 2, w = h ze / D = ze,
// and E11's boundary values are left ze+xe, right ze-xe, bottom ze+ye, top ze-ye,
// near 2ze-2, far ze - (2ze-2) = 2 - ze.
Scene clip_scene() {
  Scene s;
  s.width = s.height = 8;
  s.camera.D = 1, s.camera.F = 2, s.camera.h = 1;
  return s;
}

dvec4 clip_of(dvec3 e) { return {e.x, e.y, 2 * e.z - 2, e.z}; }  // the above, by hand

struct ClipRun {
  ClipOut out;
  ojson record;  // the trace record of the one polygon
};

ClipRun run_clip(const std::vector<dvec3>& eye_pts, ObjectClip decision = ObjectClip::Clip) {
  const Scene s = clip_scene();
  WorldOut w;
  Topology& t = w.topology;
  t.offsets = {0, uint32_t(eye_pts.size())};
  for (uint32_t k = 0; k < eye_pts.size(); ++k) t.corner_vertex.push_back(k);
  t.object = {0}, t.first_polygon = {0}, t.first_vertex = {0};
  EyeOut eye{eye_pts};
  CullOut cull{{0}};
  Plan plan;
  plan.object_clip = {decision};
  plan.object_why = {"by hand"};
  TraceFilter filter;
  StageLog log(Stage::Clip, filter, "unused-trace-dir");
  ClipWitness seen{filter};
  ClipRun r{clip_stage(s, plan, w, eye, cull, &seen), {}};
  record_clip(plan, w, eye, seen, log);
  const ojson j = log.to_json();
  if (j["records"].size() == 1) r.record = j["records"][0];
  return r;
}

std::vector<dvec4> polygon(const ClipOut& c, size_t k) {
  std::vector<dvec4> p;
  for (uint32_t i : c.corners(k)) p.push_back(c.vertices[i].p);
  return p;
}

bool near(const dvec4& a, const dvec4& b, double eps = 1e-12) {
  for (int i = 0; i < 4; ++i)
    if (std::abs(a[i] - b[i]) > eps) return false;
  return true;
}

std::string show(const std::vector<dvec4>& p) {
  std::string s;
  for (const dvec4& v : p)
    s += "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) +
         ", " + std::to_string(v.w) + ") ";
  return s;
}

// Same polygon: the same vertices in the same cyclic order, starting anywhere.
bool same_cycle(const std::vector<dvec4>& got, const std::vector<dvec4>& want) {
  if (got.size() != want.size()) return false;
  const size_t n = got.size();
  for (size_t r = 0; r < n; ++r) {
    bool ok = true;
    for (size_t i = 0; i < n && ok; ++i) ok = near(got[(i + r) % n], want[i]);
    if (ok) return true;
  }
  return n == 0;
}

// One plane's crossings in the trace record: [(b0, b1, t), ...]
struct Crossing {
  double b0, b1, t;
};
std::vector<Crossing> crossings(const ojson& rec, const std::string& plane) {
  std::vector<Crossing> c;
  if (!rec.contains("planes")) return c;
  for (const ojson& p : rec["planes"])
    if (p["plane"] == plane)
      for (const ojson& x : p["crossings"])
        c.push_back({x["b0"].get<double>(), x["b1"].get<double>(), x["t"].get<double>()});
  return c;
}

// Checks one plane's two crossings against hand values, in either order. The hand values
// follow the polygon's edge order; the trace walks each crossing edge from its inside end
// (b0 > 0), so a hand value with b0 < 0 is the same crossing seen from the other end:
// b0 and b1 swap and t becomes 1 - t.
void check_crossings(const ojson& rec, const std::string& plane, std::vector<Crossing> want) {
  std::vector<Crossing> got = crossings(rec, plane);
  for (Crossing& w : want)
    if (w.b0 < 0) w = {w.b1, w.b0, 1 - w.t};
  INFO("plane " << plane);
  REQUIRE(got.size() == want.size());
  auto by_b0 = [](const Crossing& a, const Crossing& b) { return a.b0 < b.b0; };
  std::sort(got.begin(), got.end(), by_b0), std::sort(want.begin(), want.end(), by_b0);
  for (size_t i = 0; i < got.size(); ++i) {
    CHECK(got[i].b0 == doctest::Approx(want[i].b0));
    CHECK(got[i].b1 == doctest::Approx(want[i].b1));
    CHECK(got[i].t == doctest::Approx(want[i].t));
    CHECK(got[i].t == doctest::Approx(got[i].b0 / (got[i].b0 - got[i].b1)));
  }
}

void check_clipped(const ClipRun& r, const std::vector<dvec4>& want) {
  REQUIRE(r.out.size() == 1);
  const std::vector<dvec4> got = polygon(r.out, 0);
  INFO("got  " << show(got));
  INFO("want " << show(want));
  CHECK(same_cycle(got, want));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// E9: backface elimination.

TEST_CASE("E9: a triangle clockwise as the viewer sees it is visible, counter-clockwise culled") {
  CHECK(visible_faces(two_sided_triangle("", "")) == std::vector<uint32_t>{0});
}

TEST_CASE("E9: with front_face ccw for the scene the verdicts are reversed") {
  CHECK(visible_faces(two_sided_triangle(R"("front_face": "ccw", )", "")) ==
        std::vector<uint32_t>{1});
}

TEST_CASE("E9: with front_face ccw for one object the verdicts are reversed") {
  CHECK(visible_faces(two_sided_triangle("", R"("front_face": "ccw", )")) ==
        std::vector<uint32_t>{1});
}

TEST_CASE("E9: a mirrored triangle (scale -1,1,1) keeps its front face visible") {
  // Mirrored in x the front face's outward normal (0,0,-1) is unchanged: it still faces the eye,
  // although its corners (0,1,5), (-1,-1,5), (1,-1,5) now run counter-clockwise on screen.
  CHECK(visible_faces(two_sided_triangle("", R"("transform": [{"scale": [-1, 1, 1]}], )")) ==
        std::vector<uint32_t>{0});
}

TEST_CASE("E9: with culling off both sides are kept") {
  CHECK(visible_faces(two_sided_triangle("", R"("cull": false, )")) == std::vector<uint32_t>{0, 1});
}

TEST_CASE("E9: a cube to the right of the view axis shows its near face and its left face") {
  // Translated to (2,0,5): face 0 lies at z = 4 (outward -z, eye at z = 0 < 4: visible);
  // face 2 lies at x = 1 (outward -x, eye at x = 0 < 1: visible). Worked for face 2:
  // P = (1,-1,4), (1,-1,6), (1,1,6), (1,1,4); Newell from P0: (0,0,2)x(0,2,2) + (0,2,2)x(0,2,0)
  // = (-4,0,0) + (-4,0,0) = (-8,0,0); V = -P0 = (-1,1,-4); Np.V = 8 > 0.
  CHECK(visible_faces(cube(R"([{"translate": [2, 0, 5]}])")) == std::vector<uint32_t>{0, 2});
}

TEST_CASE("E9: a mirrored cube still culls its back faces: the mirror shows face 3, not face 2") {
  // scale (-1,1,1) then translate (2,0,5): model x = +1 (face 3) lands at world x = 1, facing the
  // eye. Face 3: P = (1,-1,4), (1,1,4), (1,1,6), (1,-1,6); Newell (0,2,0)x(0,2,2) + (0,2,2)x(0,0,2)
  // = (8,0,0); det < 0 turns it to (-8,0,0); V = (-1,1,-4): Np.V = 8 > 0, visible. Without the
  // turn, the visible set would be the back faces {1, 2, 4, 5}.
  CHECK(visible_faces(cube(R"([{"scale": [-1, 1, 1]}, {"translate": [2, 0, 5]}])")) ==
        std::vector<uint32_t>{0, 3});
}

TEST_CASE("E9: a cube seen from inside shows nothing, with or without a mirror") {
  // The eye at the cube's centre is behind every outward face.
  CHECK(visible_faces(cube(R"([{"scale": 2}])")).empty());
  CHECK(visible_faces(cube(R"([{"scale": [-2, 2, 2]}])")).empty());
}

// ---------------------------------------------------------------------------------------------
// E10, E11: the clip volume and boundary values.

TEST_CASE("E11: boundary values are w+x, w-x, w+y, w-y, z, w-z") {
  const Boundaries b = boundaries(dvec4(0.5, -0.25, 0.75, 2));
  const double want[6] = {2.5, 1.5, 1.75, 2.25, 0.75, 1.25};
  for (int i = 0; i < 6; ++i) CHECK(b.b[i] == doctest::Approx(want[i]));
  CHECK(std::string(kPlaneNames[0]) == "left");
  CHECK(std::string(kPlaneNames[4]) == "near");
  CHECK(std::string(kPlaneNames[5]) == "far");
}

TEST_CASE("E10: the clip tests' projection is x = xe, y = ye, z = 2ze - 2, w = ze") {
  const Scene s = clip_scene();
  const dmat4 P = perspective(s.camera, 1.0);
  for (dvec3 e : {dvec3(0.5, -1, 1.5), dvec3(-3, 2, 0.25), dvec3(1, 1, -1)}) {
    const dvec4 c = P * dvec4(e, 1);
    CHECK(near(c, clip_of(e)));
  }
}

// ---------------------------------------------------------------------------------------------
// E12: trivial accept and reject.

TEST_CASE("E12: a polygon inside every plane is accepted unchanged") {
  const std::vector<dvec3> e = {{0, 0, 1.5}, {0.5, 0.5, 1.75}, {-0.5, 0.25, 1.25}};
  const ClipRun r = run_clip(e);
  REQUIRE(r.out.size() == 1);
  const std::vector<dvec4> got = polygon(r.out, 0);
  REQUIRE(got.size() == 3);
  // (0,0,1,1.5), (0.5,0.5,1.5,1.75), (-0.5,0.25,0.5,1.25), in the same order
  for (int i = 0; i < 3; ++i) CHECK(near(got[i], clip_of(e[i])));
  CHECK(r.record["verdict"] == "accept");
}

TEST_CASE("E12: a polygon touching a plane (b = 0) but inside is accepted unchanged") {
  // (-1.5, 0, 1.5): left b = w + x = 0.
  const std::vector<dvec3> e = {{-1.5, 0, 1.5}, {0.5, 0.5, 1.5}, {0.5, -0.5, 1.5}};
  const ClipRun r = run_clip(e);
  REQUIRE(r.out.size() == 1);
  const std::vector<dvec4> got = polygon(r.out, 0);
  REQUIRE(got.size() == 3);
  for (int i = 0; i < 3; ++i) CHECK(near(got[i], clip_of(e[i])));
}

TEST_CASE("E12: a polygon wholly outside the right plane is rejected, naming it") {
  // w - x = 1.5 - 3 = -1.5, 1.5 - 4 = -2.5, -2.5: all outside right; left, top, bottom, near, far
  // inside.
  const ClipRun r = run_clip({{3, 0, 1.5}, {4, 1, 1.5}, {4, -1, 1.5}});
  CHECK(r.out.size() == 0);
  CHECK(r.out.corner_vertex.empty());  // no corner refers to any vertex
  CHECK(r.record["verdict"] == "reject");
  CHECK(r.record["outside"] == ojson::array({"right"}));
}

TEST_CASE(
    "E12: a polygon behind the eye is rejected by near and by every other plane it is wholly outside") {
  // (0,0,-1): clip (0,0,-4,-1); (1,0,-1): (1,0,-4,-1); (0,1,-2): (0,1,-6,-2).
  // left w+x: -1, 0, -2 (not all < 0); right w-x: -1, -2, -2; bottom w+y: -1, -1, -1;
  // top w-y: -1, -1, -3; near z: -4, -4, -6; far w-z: 3, 3, 4.
  const ClipRun r = run_clip({{0, 0, -1}, {1, 0, -1}, {0, 1, -2}});
  CHECK(r.out.size() == 0);
  CHECK(r.record["verdict"] == "reject");
  CHECK(r.record["outside"] == ojson::array({"right", "bottom", "top", "near"}));
}

TEST_CASE("E12: the plan's object-level reject and accept are honoured") {
  const std::vector<dvec3> crossing = {{-2.5, 0, 1.5}, {0.5, 1, 1.5}, {0.5, -1, 1.5}};
  CHECK(run_clip(crossing, ObjectClip::Reject).out.size() == 0);
  const ClipRun accepted = run_clip(crossing, ObjectClip::Accept);
  REQUIRE(accepted.out.size() == 1);
  CHECK(polygon(accepted.out, 0).size() == 3);  // passed through unclipped, as the plan said
}

// ---------------------------------------------------------------------------------------------
// E13: one edge crossing each of the six planes. Each triangle has one vertex A outside exactly
// one plane; edges A->B and C->A cross it; B->C is inside.

TEST_CASE("E13: an edge crossing the left plane gets t = b0/(b0-b1)") {
  // A (-2.5,0,1.5) -> clip (-2.5,0,1,1.5), left b = -1; B (0.5,1,1.5): b = 2; C (0.5,-1,1.5): b
  // = 2. A->B: t = -1/(-1-2) = 1/3, P = A + (B-A)/3 = (-1.5, 1/3, 1, 1.5)   (x = -w) C->A: t =
  // 2/(2+1) = 2/3, P = C + 2/3 (A-C) = (0.5-2, -1+2/3, 1, 1.5) = (-1.5, -1/3, 1, 1.5)
  const ClipRun r = run_clip({{-2.5, 0, 1.5}, {0.5, 1, 1.5}, {0.5, -1, 1.5}});
  check_clipped(
      r, {{-1.5, 1.0 / 3, 1, 1.5}, {0.5, 1, 1, 1.5}, {0.5, -1, 1, 1.5}, {-1.5, -1.0 / 3, 1, 1.5}});
  check_crossings(r.record, "left", {{-1, 2, 1.0 / 3}, {2, -1, 2.0 / 3}});
}

TEST_CASE("E13: an edge crossing the right plane gets t = b0/(b0-b1)") {
  // A (2.5,0,1.5): right b = w - x = -1; B (-0.5,-1,1.5), C (-0.5,1,1.5): b = 2.
  // A->B: t = 1/3, P = (2.5-1, -1/3) = (1.5, -1/3); C->A: t = 2/3, P = (-0.5+2, 1-2/3) = (1.5,
  // 1/3).
  const ClipRun r = run_clip({{2.5, 0, 1.5}, {-0.5, -1, 1.5}, {-0.5, 1, 1.5}});
  check_clipped(
      r, {{1.5, -1.0 / 3, 1, 1.5}, {-0.5, -1, 1, 1.5}, {-0.5, 1, 1, 1.5}, {1.5, 1.0 / 3, 1, 1.5}});
  check_crossings(r.record, "right", {{-1, 2, 1.0 / 3}, {2, -1, 2.0 / 3}});
}

TEST_CASE("E13: an edge crossing the bottom plane gets t = b0/(b0-b1)") {
  // A (0,-2.5,1.5): bottom b = w + y = -1; B (1,0.5,1.5), C (-1,0.5,1.5): b = 2.
  // A->B: t = 1/3, P = (1/3, -1.5); C->A: t = 2/3, P = (-1+2/3, 0.5-2) = (-1/3, -1.5).
  const ClipRun r = run_clip({{0, -2.5, 1.5}, {1, 0.5, 1.5}, {-1, 0.5, 1.5}});
  check_clipped(
      r, {{1.0 / 3, -1.5, 1, 1.5}, {1, 0.5, 1, 1.5}, {-1, 0.5, 1, 1.5}, {-1.0 / 3, -1.5, 1, 1.5}});
  check_crossings(r.record, "bottom", {{-1, 2, 1.0 / 3}, {2, -1, 2.0 / 3}});
}

TEST_CASE("E13: an edge crossing the top plane gets t = b0/(b0-b1)") {
  // A (0,2.5,1.5): top b = w - y = -1; B (-1,-0.5,1.5), C (1,-0.5,1.5): b = 2.
  // A->B: t = 1/3, P = (-1/3, 1.5); C->A: t = 2/3, P = (1-2/3, -0.5+2) = (1/3, 1.5).
  const ClipRun r = run_clip({{0, 2.5, 1.5}, {-1, -0.5, 1.5}, {1, -0.5, 1.5}});
  check_clipped(
      r, {{-1.0 / 3, 1.5, 1, 1.5}, {-1, -0.5, 1, 1.5}, {1, -0.5, 1, 1.5}, {1.0 / 3, 1.5, 1, 1.5}});
  check_crossings(r.record, "top", {{-1, 2, 1.0 / 3}, {2, -1, 2.0 / 3}});
}

TEST_CASE("E13: an edge crossing the near plane gets t = b0/(b0-b1)") {
  // A (0,0,0.5) -> (0,0,-1,0.5): near b = z = -1. B (0.5,0,1.75) -> (0.5,0,1.5,1.75): b = 1.5.
  // C (0,-0.5,1.25) -> (0,-0.5,0.5,1.25): b = 0.5.
  // A->B: t = -1/(-1-1.5) = 0.4, P = A + 0.4 (0.5, 0, 2.5, 1.25) = (0.2, 0, 0, 1)
  // C->A: t = 0.5/(0.5+1) = 1/3, P = C + (0, 0.5, -1.5, -0.75)/3 = (0, -1/3, 0, 1)
  const ClipRun r = run_clip({{0, 0, 0.5}, {0.5, 0, 1.75}, {0, -0.5, 1.25}});
  check_clipped(r,
                {{0.2, 0, 0, 1}, {0.5, 0, 1.5, 1.75}, {0, -0.5, 0.5, 1.25}, {0, -1.0 / 3, 0, 1}});
  check_crossings(r.record, "near", {{-1, 1.5, 0.4}, {0.5, -1, 1.0 / 3}});
}

TEST_CASE("E13: an edge crossing the far plane gets t = b0/(b0-b1)") {
  // A (0,0,3) -> (0,0,4,3): far b = w - z = -1. B (0.5,0,1.5) -> (0.5,0,1,1.5): b = 0.5.
  // C (0,-0.5,1.25) -> (0,-0.5,0.5,1.25): b = 0.75.
  // A->B: t = -1/(-1-0.5) = 2/3, P = A + 2/3 (0.5, 0, -3, -1.5) = (1/3, 0, 2, 2)        (z = w)
  // C->A: t = 0.75/1.75 = 3/7, P = C + 3/7 (0, 0.5, 3.5, 1.75) = (0, -2/7, 2, 2)
  const ClipRun r = run_clip({{0, 0, 3}, {0.5, 0, 1.5}, {0, -0.5, 1.25}});
  check_clipped(r,
                {{1.0 / 3, 0, 2, 2}, {0.5, 0, 1, 1.5}, {0, -0.5, 0.5, 1.25}, {0, -2.0 / 7, 2, 2}});
  check_crossings(r.record, "far", {{-1, 0.5, 2.0 / 3}, {0.75, -1, 3.0 / 7}});
}

TEST_CASE("E13: a vertex exactly on a plane (b = 0) is kept once, not doubled") {
  // A (-1.5,0,1.5): left b = 0; B (0.5,0.5,1.5): b = 2; C (-2.5,-0.5,1.5): b = -1.
  // A->B: A kept, no strict crossing. B->C: B kept, t = 2/3, P = B + 2/3 (-3, -1, 0, 0)
  // = (-1.5, -1/6, 1, 1.5). C->A: b0 = -1, b1 = 0 is not a strict crossing: no new vertex.
  const ClipRun r = run_clip({{-1.5, 0, 1.5}, {0.5, 0.5, 1.5}, {-2.5, -0.5, 1.5}});
  check_clipped(r, {{-1.5, 0, 1, 1.5}, {0.5, 0.5, 1, 1.5}, {-1.5, -1.0 / 6, 1, 1.5}});
  check_crossings(r.record, "left", {{2, -1, 2.0 / 3}});
}

TEST_CASE("E13: a polygon with a vertex behind the eye (w < 0) is clipped to w > 0 and z >= 0") {
  // A (0,0,-1) -> (0,0,-4,-1): w < 0, outside left, right, bottom, top and near.
  const std::vector<dvec3> e = {{0, 0, -1}, {0.5, 0.5, 1.5}, {-0.5, 0.5, 1.5}};
  const ClipRun r = run_clip(e);
  REQUIRE(r.out.size() == 1);
  const std::vector<dvec4> got = polygon(r.out, 0);
  INFO("got " << show(got));
  CHECK(got.size() >= 3);
  for (const dvec4& v : got) {
    CHECK(v.w > 0);
    CHECK(v.z >= -1e-12);
    const Boundaries b = boundaries(v);
    for (int i = 0; i < 6; ++i) CHECK(b.b[i] >= -1e-12);
  }
  // In eye space the frustum is |xe| <= ze, |ye| <= ze, 1 <= ze <= 2. A->B reaches ze = 1 at
  // t = 2/2.5 = 0.8: (0.4, 0.4, 1); A->C at (-0.4, 0.4, 1); both are well inside the side planes,
  // so the result is the quad (0.4,0.4,1), B, C, (-0.4,0.4,1), in clip coordinates:
  check_clipped(r, {{0.4, 0.4, 0, 1}, {0.5, 0.5, 1, 1.5}, {-0.5, 0.5, 1, 1.5}, {-0.4, 0.4, 0, 1}});
  // B and C are inside every plane and survive as they were.
  auto has = [&](const dvec4& p) {
    return std::any_of(got.begin(), got.end(), [&](const dvec4& v) { return near(v, p); });
  };
  CHECK(has(clip_of(e[1])));
  CHECK(has(clip_of(e[2])));
  // No vertex appears twice in a row.
  for (size_t i = 0; i < got.size(); ++i) CHECK_FALSE(near(got[i], got[(i + 1) % got.size()]));
  // After the divide every vertex lands inside the image (no wrap-around through w < 0).
  const ScreenOut s = screen_stage(clip_scene(), r.out);
  REQUIRE(s.size() == 1);
  for (uint32_t i : s.corners(0)) {
    const ScreenVertex& v = s.vertices[i];
    CHECK(v.x >= -1e-9);
    CHECK(v.x <= 8 + 1e-9);
    CHECK(v.y >= -1e-9);
    CHECK(v.y <= 8 + 1e-9);
    CHECK(v.z >= -1e-12);
    CHECK(v.z <= 1 + 1e-12);
  }
}

TEST_CASE("E13: a triangle from behind the eye is cut to exactly its part inside the frustum") {
  // Eye space: A (0,0,-1), B (0,0.5,2), C (0.5,0,2); the frustum is |xe| <= ze, |ye| <= ze,
  // 1 <= ze <= 2. The triangle has xe, ye >= 0 and |xe|, |ye| <= ze wherever ze >= 1, so only
  // the near plane really cuts it: A->B reaches ze = 1 at t = 2/3: (0, 1/3, 1); A->C at
  // (1/3, 0, 1). The result is the quad (0,1/3,1), B, C, (1/3,0,1); B and C lie on the far plane
  // (b = 0) and stay single. In clip coordinates (x, y, 2ze-2, ze):
  //   (0, 1/3, 0, 1), (0, 0.5, 2, 2), (0.5, 0, 2, 2), (1/3, 0, 0, 1).
  // (By the planes in turn: left makes w = 0 and w < 0 vertices, right, top and near cut those
  // away again; the arithmetic is in the lecture's order, the result is the same set.)
  const ClipRun r = run_clip({{0, 0, -1}, {0, 0.5, 2}, {0.5, 0, 2}});
  check_clipped(r, {{0, 1.0 / 3, 0, 1}, {0, 0.5, 2, 2}, {0.5, 0, 2, 2}, {1.0 / 3, 0, 0, 1}});
}

// ---- lists that pass whole are viewed, not copied ----------------------------------------------

TEST_CASE(
    "IndexList: a view reads the list it views, and a write or a copy makes a list of its own") {
  const std::vector<uint32_t> source{4, 5, 6};
  IndexList l;
  l.view(source);
  CHECK(l.viewing());
  CHECK(l.data() == source.data());
  CHECK(std::vector<uint32_t>(l.begin(), l.end()) == source);
  const IndexList copy = l;  // a copy owns its values
  CHECK_FALSE(copy.viewing());
  CHECK(copy.data() != source.data());
  CHECK(copy == l);
  l.push_back(7);  // a write: the view becomes a list of its own, the viewed list untouched
  CHECK_FALSE(l.viewing());
  CHECK(std::vector<uint32_t>(l.begin(), l.end()) == std::vector<uint32_t>{4, 5, 6, 7});
  CHECK(source == std::vector<uint32_t>{4, 5, 6});
  // A list viewed by another keeps its buffer when moved, so the view still reads it.
  IndexList owner{1, 2, 3}, viewer;
  viewer.view(owner);
  const uint32_t* buffer = owner.data();
  const IndexList moved = std::move(owner);
  CHECK(moved.data() == buffer);
  CHECK(viewer.data() == buffer);
  CHECK(owner.empty());  // the list moved from is empty, not a view of the moved buffer
  viewer.clear();
  CHECK_FALSE(viewer.viewing());
  CHECK(viewer.empty());
}

namespace {

// Two triangles at ze = 1.5 (inside the clip scene's frustum: |xe|, |ye| <= ze, 1 <= ze <= 2)
// sharing the edge 1-2, unless `out_x` moves vertex 3 outside the right plane (xe > ze).
struct TwoTriangles {
  WorldOut world;
  EyeOut eye;
  CullOut cull{{0, 1}};
  Plan plan;
  explicit TwoTriangles(double out_x = 0.5) {
    Topology& t = world.topology;
    t.corner_vertex = {0, 1, 2, 2, 1, 3}, t.offsets = {0, 3, 6};
    t.object = {0, 0}, t.first_polygon = {0}, t.first_vertex = {0}, t.vertices = 4;
    eye.positions = {{-0.5, 0.5, 1.5}, {0.5, 0.5, 1.5}, {-0.5, -0.5, 1.5}, {out_x, -0.5, 1.5}};
    plan.object_clip = {ObjectClip::Clip};
    plan.object_why = {"by hand"};
  }
  ClipOut clip(bool traced) const {
    TraceFilter filter;
    ClipWitness seen{filter};
    return clip_stage(clip_scene(), plan, world, eye, cull, traced ? &seen : nullptr);
  }
};

std::vector<uint32_t> values(const IndexList& l) { return {l.begin(), l.end()}; }

}  // namespace

TEST_CASE("E12: when every polygon passes whole, the clipper's lists are the world's, viewed") {
  const TwoTriangles in;
  const ClipOut untraced = in.clip(false), traced = in.clip(true);
  // By hand: both triangles whole, corner for corner, in the cull's order.
  const std::vector<uint32_t> corners{0, 1, 2, 2, 1, 3}, offsets{0, 3, 6}, ids{0, 1};
  for (const ClipOut* c : {&untraced, &traced}) {
    CHECK(values(c->corner_vertex) == corners);
    CHECK(values(c->offsets) == offsets);
    CHECK(values(c->ids) == ids);
    CHECK(c->vertices.size() == 4);  // no new vertex
  }
  CHECK(untraced.corner_vertex.data() == in.world.topology.corner_vertex.data());
  CHECK(untraced.offsets.data() == in.world.topology.offsets.data());
  CHECK(untraced.ids.data() == in.cull.visible.data());
  CHECK_FALSE(traced.corner_vertex.viewing());  // a traced run builds them as it notes each
  // The screen stage's polygons are the clipper's, viewed in turn.
  const ScreenOut s = screen_stage(clip_scene(), untraced);
  CHECK(s.corner_vertex.data() == in.world.topology.corner_vertex.data());
  CHECK(values(s.ids) == ids);
}

TEST_CASE(
    "E12: a polygon culled, or one vertex outside a plane, and the clipper builds its lists") {
  TwoTriangles culled;
  culled.cull.visible = {1};
  const ClipOut c = culled.clip(false);
  CHECK_FALSE(c.corner_vertex.viewing());
  CHECK(values(c.corner_vertex) == std::vector<uint32_t>{2, 1, 3});
  CHECK(values(c.ids) == std::vector<uint32_t>{1});
  // Vertex 3 at xe = 2 > ze = 1.5: triangle 1 is cut by the right plane and gets new vertices
  // (from 4 on); triangle 0 still passes whole, referring to the world's vertices.
  const TwoTriangles cut(2.0);
  const ClipOut k = cut.clip(false);
  CHECK_FALSE(k.corner_vertex.viewing());
  REQUIRE(k.size() == 2);
  CHECK(values(k.ids) == std::vector<uint32_t>{0, 1});
  CHECK(std::vector<uint32_t>(k.corners(0).begin(), k.corners(0).end()) ==
        std::vector<uint32_t>{0, 1, 2});
  for (uint32_t v : k.corners(1)) CHECK(v >= 4);
}
