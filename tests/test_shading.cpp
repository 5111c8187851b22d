// Shading: the Phong reflection model (E24), Gouraud (E20, E21), Phong shading (E22), vertex
// normals (E23, E7), perspective-correct interpolation (E26), attributes through the clipper
// (E13), texture lookup, and the reduced plan against the full plan on the shading lessons.
//
// Every expected value is worked out here, by hand from the equations (the arithmetic is in
// the comments) or by a second method written in this file (E24 summed term by term, screen
// barycentric weights, E14/E15 projections by hand), never copied from an earlier run.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "images.h"
#include "pipeline/reflection.h"
#include "pipeline/stages.h"
#include "plan/plan.h"
#include "records/records.h"
#include "run/pipeline.h"
#include "scene/load.h"
#include "scene/transforms.h"
#include "scratch.h"

using namespace pt;
namespace fs = std::filesystem;

namespace {

const std::string kLessons = std::string(PIPETRACE_SOURCE_DIR) + "/lessons";

Scene parse(const ojson& j) { return parse_scene(j.dump(), "shading-test.json", "."); }

Frame render(const Scene& s, const Plan& p) {
  Recorder off;  // records nothing
  return run_pipeline(s, p, off).frame;
}

// Every stage's output, for tests that need to know which polygon drew a pixel.
struct Stages : StageOutputs {
  Plan plan;
  Frame frame;
};

Stages run_stages(const Scene& s, const Plan& plan) {
  Stages r;
  r.plan = plan;
  Recorder off;
  RunResult run = run_pipeline(s, plan, off);
  static_cast<StageOutputs&>(r) = std::move(run.stages);
  r.frame = std::move(run.frame);
  return r;
}

dvec3 pixel(const Frame& f, int i, int j) {
  const size_t p = 3 * (size_t(j) * f.width + i);
  return {f.rgb[p], f.rgb[p + 1], f.rgb[p + 2]};
}

bool covered(const Frame& f, int i, int j) { return f.depth[size_t(j) * f.width + i] < 1.0f; }

double max_diff(const dvec3& a, const dvec3& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

std::string str(const dvec3& v) {
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

// E24 as the lecture writes it, summed term by term (a second method: reflect() splits it into
// A and S instead): I = ka C I_amb + Σ Ii [kd C max(0, N.L) + ks max(0, R.V)^n], the specular
// term 0 where N.L <= 0.
dvec3 e24(const Scene& s, const Material& m, const dvec3& C, const dvec3& P, const dvec3& N,
          const dvec3& E) {
  dvec3 I_amb(0.0);
  for (const Light& l : s.lights)
    if (l.type == Light::Ambient) I_amb += l.intensity;
  dvec3 I = m.ka * C * I_amb;
  const dvec3 V = glm::normalize(E - P);
  for (const Light& l : s.lights) {
    if (l.type == Light::Ambient) continue;
    const dvec3 L =
        l.type == Light::Point ? glm::normalize(l.position - P) : -glm::normalize(l.direction);
    const double NL = glm::dot(N, L);
    if (NL <= 0) continue;  // no diffuse, and no specular, from a light behind the surface
    const dvec3 R = 2.0 * NL * N - L;
    const double RV = glm::dot(R, V);
    I += l.intensity * (m.kd * C * NL + dvec3(RV > 0 ? m.ks * std::pow(RV, m.n) : 0.0));
  }
  return I;
}

// A floor grid at y = -0.5, x from -6 to 6 (4 columns), z from -2 to 12 (4 rows), each quad
// clockwise seen from above ((x0,z0) (x0,z1) (x1,z1) (x1,z0)), so its Newell normal is +y.
ojson floor_grid() {
  ojson v = ojson::array(), f = ojson::array();
  for (int r = 0; r <= 4; ++r)
    for (int c = 0; c <= 4; ++c) v.push_back({-6.0 + 3.0 * c, -0.5, -2.0 + 3.5 * r});
  auto idx = [](int c, int r) { return r * 5 + c; };
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      f.push_back({idx(c, r), idx(c, r + 1), idx(c + 1, r + 1), idx(c + 1, r)});
  return {
      {"name", "floor"},
      {"vertices", v},
      {"faces", f},
      {"material", {{"color", {0.7, 0.6, 0.5}}, {"ka", 1}, {"kd", 0.6}, {"ks", 0.3}, {"n", 8}}}};
}

// The lesson cube: every face clockwise seen from outside, so every Newell normal points out.
//   0 [0,3,2,1] z = -1    1 [4,5,6,7] z = +1    2 [0,4,7,3] x = -1
//   3 [1,2,6,5] x = +1    4 [3,7,6,2] y = +1    5 [0,1,5,4] y = -1
ojson cube_object() {
  return ojson::parse(R"({"vertices": [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                                       [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
                          "faces": [[0, 3, 2, 1], [4, 5, 6, 7], [0, 4, 7, 3], [1, 2, 6, 5], [3, 7, 6, 2], [0, 1, 5, 4]]})");
}

// The 2x2 texture of the sampling test, row 0 at the top:
//   TL (1, 0, 0)        TR (0, 1, 0)
//   BL (0, 0, 1)        BR (0.2, 0.4, 0.6)
const dvec3 kTL(1, 0, 0), kTR(0, 1, 0), kBL(0, 0, 1), kBR(0.2, 0.4, 0.6);
// A texel is stored as float: 0.2f is not 0.2, so compare to float precision.
bool same(const dvec3& a, const dvec3& b) { return max_diff(a, b) < 1e-6; }
Texture two_by_two(Sampling sampling) {
  Texture t;
  t.source = "by hand";
  t.width = t.height = 2;
  t.sampling = sampling;
  for (const dvec3& c : {kTL, kTR, kBL, kBR})
    t.rgb.insert(t.rgb.end(), {float(c.r), float(c.g), float(c.b)});
  return t;
}

// A camera at the origin looking down +z (eye space = world space), D = 1, F = 2, h = 1, and a
// square image, so E10 is x = xe, y = ye, z = hF/(D(F-D)) ze - hF/(F-D) = 2 ze - 2, w = ze.
Scene clip_scene() {
  Scene s;
  s.width = s.height = 8;
  s.camera.D = 1, s.camera.F = 2, s.camera.h = 1;
  return s;
}

// One triangle through clip_stage with 5 attributes per vertex (I: 3, uv: 2), traced.
// The world output is kept beside the clip output, whose world vertices' values are a view of it.
struct ClipResult {
  std::unique_ptr<WorldOut> world;
  ClipOut out;
  ojson record;
};
ClipResult clip_triangle(const std::vector<dvec3>& eye_pts,
                         const std::vector<std::vector<double>>& attributes) {
  const Scene s = clip_scene();
  auto world = std::make_unique<WorldOut>();
  WorldOut& w = *world;
  Topology& t = w.topology;
  t.offsets = {0, 3}, t.corner_vertex = {0, 1, 2}, t.object = {0}, t.first_polygon = {0},
  t.first_vertex = {0}, t.vertices = 3;
  for (const auto& a : attributes) w.attributes.insert(w.attributes.end(), a.begin(), a.end());
  Plan plan;
  plan.object_clip = {ObjectClip::Clip};
  plan.object_why = {"by hand"};
  plan.attributes.I = plan.attributes.add(3);
  plan.attributes.uv = plan.attributes.add(2);
  const EyeOut eye{eye_pts};
  const CullOut cull{{0}};
  TraceFilter filter;
  StageLog log(Stage::Clip, filter, "unused-trace-dir");
  ClipWitness seen{filter};
  ClipResult r{std::move(world), clip_stage(s, plan, w, eye, cull, &seen), {}};
  record_clip(plan, w, eye, seen, log);
  const ojson j = log.to_json();
  if (j["records"].size() == 1) r.record = j["records"][0];
  return r;
}

// Corner i of the clipped polygon (the only one): its position and attributes.
void check_vertex(const ClipOut& c, uint32_t i, const dvec4& p, const std::vector<double>& a) {
  INFO("clipped corner " << i);
  REQUIRE(c.size() == 1);
  REQUIRE(i < c.corners(0).size());
  const uint32_t v = c.corners(0)[i];
  for (int k = 0; k < 4; ++k) CHECK(c.vertices[v].p[k] == doctest::Approx(p[k]).epsilon(1e-12));
  REQUIRE(c.layout.count == int(a.size()));
  for (size_t k = 0; k < a.size(); ++k)
    CHECK(c.attributes_of(v)[k] == doctest::Approx(a[k]).epsilon(1e-12));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. E24 at one vertex, by hand.

TEST_CASE(
    "shading: E24 at one vertex by hand, through reflect() and the world stage of a Gouraud object") {
  // The triangle (0,0,0) (0,0,1) (1,0,0) moved by translate (1,0,0): its vertex 0 is at world
  // P = (1,0,0), with the given normal N = (0,1,0) (E7 by the identity normal matrix).
  //   point light at (1,4,3), Ii = (1, 0.5, 0.5):  L = (0,4,3)/5 = (0, 0.8, 0.6),  N.L = 0.8
  //   R = 2 (N.L) N - L = (0, 1.6, 0) - (0, 0.8, 0.6) = (0, 0.8, -0.6)
  //   eye at (1,5,0):  V = (0,5,0)/5 = (0,1,0),  R.V = 0.8,  (R.V)^n = 0.8^2 = 0.64
  //   C = (0.8, 0.4, 0.2), ka = 0.5, kd = 0.5, ks = 0.25, n = 2, I_amb = (0.2, 0.2, 0.2)
  //   ka C I_amb          = 0.1 C              = (0.08, 0.04, 0.02)
  //   Ii kd C N.L         = 0.4 Ii C           = (0.32, 0.08, 0.04)
  //   Ii ks (R.V)^n       = 0.16 Ii            = (0.16, 0.08, 0.08)   (non-zero specular)
  //   I                                        = (0.56, 0.20, 0.14)
  // Split as reflect() returns it: A = ka I_amb + Σ Ii kd N.L = 0.1 + 0.4 Ii = (0.5, 0.3, 0.3),
  // S = (0.16, 0.08, 0.08), and I = C A + S.
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "camera": { "eye": [1, 5, 0], "target": [1, 0, 0], "up": [0, 0, 1] },
    "shading": "gouraud",
    "lights": [ { "type": "ambient", "intensity": [0.2, 0.2, 0.2] },
                { "type": "point", "position": [1, 4, 3], "intensity": [1, 0.5, 0.5] } ],
    "objects": [ { "material": { "color": [0.8, 0.4, 0.2], "ka": 0.5, "kd": 0.5, "ks": 0.25, "n": 2 },
                   "transform": [ { "translate": [1, 0, 0] } ],
                   "vertices": [[0, 0, 0], [0, 0, 1], [1, 0, 0]],
                   "normals": [[0, 1, 0], [0, 1, 0], [0, 1, 0]],
                   "faces": [[0, 1, 2]] } ] })");
  const Scene s = parse(j);
  const Material& m = s.objects[0].material;
  const dvec3 P(1, 0, 0), N(0, 1, 0), E = s.camera.eye;
  const dvec3 want_A(0.5, 0.3, 0.3), want_S(0.16, 0.08, 0.08), want_I(0.56, 0.20, 0.14);

  SUBCASE("reflect()") {
    const Reflection r = reflect(s, m, P, N, E);
    CHECK(max_diff(r.A, want_A) < 1e-12);
    CHECK(max_diff(r.S, want_S) < 1e-12);
    CHECK(max_diff(r.I(m.colour), want_I) < 1e-12);
    // untextured: C is the material's
    CHECK(max_diff(surface_colour(m, {0.3, 0.7}), m.colour) == 0);
  }
  SUBCASE(
      "reflect(): a light travelling the same way, given as directional, gives the same terms") {
    Scene d = s;
    d.lights[1].type = Light::Directional;
    d.lights[1].direction = glm::normalize(dvec3(0, -4, -3));  // L = -direction = (0, 0.8, 0.6)
    const Reflection r = reflect(d, m, P, N, E);
    CHECK(max_diff(r.A, want_A) < 1e-12);
    CHECK(max_diff(r.S, want_S) < 1e-12);
  }
  SUBCASE("reflect(): a light below the surface gives neither diffuse nor specular") {
    // Light at (1,-4,3): L = (0,-0.8,0.6), N.L = -0.8 <= 0: A = ka I_amb = (0.1, 0.1, 0.1), S = 0.
    // (R = (0,-1.6,0) - L = (0,-0.8,-0.6), R.V = -0.8, and with n = 2 an unguarded pow would give
    // +0.64.)
    Scene d = s;
    d.lights[1].position = dvec3(1, -4, 3);
    const Reflection r = reflect(d, m, P, N, E);
    CHECK(max_diff(r.A, dvec3(0.1)) < 1e-12);
    CHECK(max_diff(r.S, dvec3(0.0)) == 0);
  }
  SUBCASE("reflect(): R.V < 0 with N.L > 0 gives no specular, even for an even n") {
    // Eye at (1,3,40): V = (0,3,40)/|.|, R.V = (0.8*3 - 0.6*40)/|.| = -21.6/40.1 < 0, so the
    // specular is 0 (max(0, R.V)^2 = 0, not (R.V)^2 > 0); the diffuse part stays A = (0.5,0.3,0.3).
    const Reflection r = reflect(s, m, P, N, dvec3(1, 3, 40));
    CHECK(max_diff(r.A, want_A) < 1e-12);
    CHECK(max_diff(r.S, dvec3(0.0)) == 0);
  }
  SUBCASE("the world stage puts I at the vertex's I slot") {
    const Plan plan = make_plan(s);
    REQUIRE(plan.vertex_lighting);
    REQUIRE(plan.attributes.I >= 0);
    const WorldOut w = world_stage(s, plan, nullptr);
    REQUIRE(w.attributes.size() == 3 * size_t(plan.attributes.count));
    const double* at = &w.attributes[0 * plan.attributes.count + plan.attributes.I];
    CHECK(max_diff(dvec3(at[0], at[1], at[2]), want_I) < 1e-12);
    CHECK(max_diff(w.positions[0], P) == 0);
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Gouraud: E20/E21 against screen-space barycentric weights; the bounds on clipped polygons.

TEST_CASE("shading: Gouraud pixels equal the vertex intensities interpolated in screen space") {
  // Camera at the origin looking down +z, D = 1, h = 1, a 16 x 16 image (aspect 1): E10 gives
  // x = xe, y = ye, w = ze; E14, E15 give the pixel x = (xe/ze + 1)/2 * 16, y = (1 - ye/ze)/2 * 16.
  // At ze = 2: x = 8 + 4 xe, y = 8 - 4 ye, so the corners
  //   (-1.5, 1.5, 2) -> (2, 2),   (1.5, 1, 2) -> (14, 4),   (-0.5, -1.5, 2) -> (6, 14),
  // all whole pixels (no 1/256 snapping moves them). Newell: (3,-0.5,0) x (1,-3,0) = (0,0,-8.5):
  // the face normal (and E23's vertex normal) is (0,0,-1), toward the eye; Np.V = 17 > 0: drawn.
  // For a triangle, E20 then E21 is the one affine function of (x, y) through the three vertex
  // values, which is the barycentric interpolation at the pixel centre (i + 1/2, j + 1/2).
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 16, "height": 16, "background": [0, 0, 0] },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "shading": "gouraud",
    "lights": [ { "type": "ambient", "intensity": [0.1, 0.1, 0.1] },
                { "type": "point", "position": [-2, 2, 0], "intensity": [0.9, 0.8, 0.7] } ],
    "objects": [ { "material": { "color": [0.8, 0.6, 0.4], "ka": 1, "kd": 0.7, "ks": 0.3, "n": 4 },
                   "vertices": [[-1.5, 1.5, 2], [1.5, 1, 2], [-0.5, -1.5, 2]],
                   "faces": [[0, 1, 2]] } ] })");
  const Scene s = parse(j);
  const Material& m = s.objects[0].material;
  const dvec3 world[3] = {{-1.5, 1.5, 2}, {1.5, 1, 2}, {-0.5, -1.5, 2}};
  const double sx[3] = {2, 14, 6}, sy[3] = {2, 4, 14};
  dvec3 I[3];
  for (int k = 0; k < 3; ++k) {
    I[k] = e24(s, m, m.colour, world[k], dvec3(0, 0, -1), s.camera.eye);
    INFO("vertex " << k << " I = " << str(I[k]));
    REQUIRE(std::max({I[k].r, I[k].g, I[k].b}) < 1.0);  // nothing clamps
  }
  // The vertices differ, so the interpolation is not trivially constant.
  REQUIRE(max_diff(I[0], I[1]) > 0.05);
  REQUIRE(max_diff(I[0], I[2]) > 0.05);

  const Frame f = render(s, make_plan(s));
  REQUIRE(f.width == 16);
  REQUIRE(f.height == 16);
  const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
  int inside = 0;
  for (int jj = 0; jj < 16; ++jj)
    for (int i = 0; i < 16; ++i) {
      const double x = i + 0.5, y = jj + 0.5;
      double l[3];
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;  // weight of k: the sub-triangle opposite it
        l[k] = ((sx[b] - sx[a]) * (y - sy[a]) - (x - sx[a]) * (sy[b] - sy[a])) / area;
      }
      const double lo = std::min({l[0], l[1], l[2]});
      INFO("pixel (" << i << ", " << jj << ") weights " << l[0] << " " << l[1] << " " << l[2]);
      if (lo < -1e-9) {
        CHECK_FALSE(covered(f, i, jj));
        continue;
      }
      if (lo > 1e-9) {
        ++inside;
        REQUIRE(covered(f, i, jj));
      }
      if (!covered(f, i, jj)) continue;  // a centre on an edge: the top-left rule decides
      const dvec3 want = l[0] * I[0] + l[1] * I[1] + l[2] * I[2];
      INFO("want " << str(want) << " got " << str(pixel(f, i, jj)));
      CHECK(max_diff(pixel(f, i, jj), want) < 1e-6);
    }
  CHECK(inside > 40);  // area 68 pixels: most centres are strictly inside
}

TEST_CASE(
    "shading: Gouraud colours stay within their polygon's vertex intensities, also where clipped") {
  // The floor y = -0.5 seen from the origin (looking down +z, D = 1, F = 50, h = 1, 48 x 32, so
  // aspect 1.5 and x = xe/1.5, w = ze). Its first row of quads (z from -2 to 1.5) crosses the
  // near plane ze = D = 1; the second (z 1.5 to 5) reaches x = +-6, beyond the sides |xe| = 1.5 ze
  // (at ze = 1.5 the view is 2.25 wide): the clipper makes new vertices on the near, left and
  // right planes. E13 puts each new vertex's I on the segment between two vertex values, E20 and
  // E21 (and E26, with positive weights) interpolate convexly: every pixel's colour lies within
  // the per-channel [min, max] of its source polygon's vertex intensities.
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 48, "height": 32, "background": [0, 0, 0] },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 50, "h": 1 },
    "shading": "gouraud",
    "lights": [ { "type": "ambient", "intensity": [0.1, 0.1, 0.1] },
                { "type": "point", "position": [1, 1, 4], "intensity": [0.8, 0.8, 0.8] } ],
    "objects": [] })");
  j["objects"].push_back(floor_grid());
  for (const char* interpolation : {"affine", "perspective"}) {
    CAPTURE(interpolation);
    j["interpolation"] = interpolation;
    const Scene s = parse(j);
    const Stages r = run_stages(s, make_plan(s));
    const Attributes& a = r.plan.attributes;
    REQUIRE(a.I >= 0);
    // The vertex intensities, against E24 summed here (all E23 normals are +y: every quad is flat).
    for (size_t v = 0; v < r.world.positions.size(); ++v) {
      const double* at = &r.world.attributes[v * a.count + a.I];
      const dvec3 want = e24(s, s.objects[0].material, s.objects[0].material.colour,
                             r.world.positions[v], dvec3(0, 1, 0), s.camera.eye);
      CHECK(max_diff(dvec3(at[0], at[1], at[2]), want) < 1e-12);
    }
    // Which clipped polygons have a vertex the clipper made on the near plane (z = 0, exactly:
    // no floor vertex lies at ze = 1) or on a side (x = +-w; no floor vertex with ze > 0 does).
    std::vector<bool> near_cut(r.clip.size()), side_cut(r.clip.size());
    for (size_t k = 0; k < r.clip.size(); ++k)
      for (uint32_t i : r.clip.corners(k)) {
        const dvec4& p = r.clip.vertices[i].p;
        near_cut[k] = near_cut[k] || p.z == 0.0;
        side_cut[k] = side_cut[k] || std::abs(p.x) == p.w;
      }
    int pixels = 0, near_pixels = 0, side_pixels = 0;
    for (int jj = 0; jj < s.height; ++jj)
      for (int i = 0; i < s.width; ++i) {
        const int32_t si = r.depth.owner[size_t(jj) * s.width + i];
        if (si < 0) continue;
        const uint32_t k = r.raster.spans[si].polygon, id = r.screen.ids[k];
        dvec3 lo(1e9), hi(-1e9);
        const Topology& t = r.world.topology;
        for (uint32_t v : t.corners(id)) {
          const double* at = &r.world.attributes[size_t(v) * a.count + a.I];
          lo = glm::min(lo, dvec3(at[0], at[1], at[2])),
          hi = glm::max(hi, dvec3(at[0], at[1], at[2]));
        }
        const dvec3 got = pixel(r.frame, i, jj);
        INFO("pixel (" << i << ", " << jj << ") polygon " << id << " colour " << str(got)
                       << " bounds " << str(lo) << " .. " << str(hi));
        for (int c = 0; c < 3; ++c) {
          CHECK(got[c] >= lo[c] - 1e-6);
          CHECK(got[c] <= hi[c] + 1e-6);
        }
        ++pixels, near_pixels += near_cut[k], side_pixels += side_cut[k];
      }
    CHECK(pixels > 200);      // the floor: about a fifth of the image
    CHECK(near_pixels > 20);  // pixels drawn by polygons the near plane cut
    CHECK(side_pixels > 20);  // and by polygons a side plane cut
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Phong shading shows the highlight Gouraud misses.

TEST_CASE(
    "shading: Phong shows the highlight in the middle of a large quad where Gouraud shows none") {
  // The quad (+-3, 0, +-3), normal +y, seen from the eye (0.5, 4, 0) looking straight down
  // (target (0.5, 0, 0), up +z). E6: U = up x N = (0,0,1) x (0,-1,0) = (1,0,0), V = N x U =
  // (0,0,1), so xe = x - 0.5, ye = z, ze = 4 - y = 4 on the quad. D = 1, h = 1, 96 x 96:
  //   pixel x = (xe/4 + 1) * 48 = 12 xe + 48,   pixel y = (1 - z/4) * 48 = 48 - 12 z,
  // so the corners land on whole pixels, x in [6, 78], y in [12, 84] (inside the view).
  // Point light at (0, 2, 0), above the quad's centre. Where is R = V on the plane? Mirror the
  // eye in the plane, (0.5, -4, 0), and join it to the light: (0,2,0) + t (0.5,-6,0) meets y = 0 at
  // t = 1/3, so the reflection point is (1/6, 0, 0), at pixel x = 12 (1/6 - 1/2) + 48 = 44,
  // y = 48 (a pixel corner). At the corners R.V < 0: e.g. at (3,0,3), L ~ (-3,2,-3), R ~ (3,2,3),
  // V ~ (-2.5,4,-3), R.V ~ -7.5 + 8 - 9 < 0; all four alike: no vertex sees any specular, and all
  // four are 3 sqrt 2 from the light's foot, so all four vertex intensities are equal.
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 96, "height": 96, "background": [0, 0, 0] },
    "camera": { "eye": [0.5, 4, 0], "target": [0.5, 0, 0], "up": [0, 0, 1], "D": 1, "F": 10, "h": 1 },
    "lights": [ { "type": "ambient", "intensity": [0.1, 0.1, 0.1] },
                { "type": "point", "position": [0, 2, 0], "intensity": [1, 1, 1] } ],
    "objects": [ { "material": { "color": [0.2, 0.4, 0.8], "ka": 1, "kd": 0.5, "ks": 0.4, "n": 50 },
                   "vertices": [[-3, 0, -3], [-3, 0, 3], [3, 0, 3], [3, 0, -3]],
                   "faces": [[0, 1, 2, 3]] } ] })");
  auto world_of = [](double px, double py) {
    return dvec3((px - 48) / 12 + 0.5, 0, (48 - py) / 12);
  };
  auto sum = [](const dvec3& c) { return c.r + c.g + c.b; };
  struct Peak {
    double value = -1;
    int i = -1, j = -1;
  };
  auto brightest = [&](const Frame& f) {
    Peak p;
    for (int jj = 0; jj < f.height; ++jj)
      for (int i = 0; i < f.width; ++i)
        if (covered(f, i, jj) && sum(pixel(f, i, jj)) > p.value) p = {sum(pixel(f, i, jj)), i, jj};
    return p;
  };

  j["shading"] = "gouraud";
  const Scene sg = parse(j);
  const Material& m = sg.objects[0].material;
  double vmax = -1, vmin = 1e9;
  for (const dvec3& v : sg.objects[0].vertices) {
    const double I = sum(e24(sg, m, m.colour, v, dvec3(0, 1, 0), sg.camera.eye));
    vmax = std::max(vmax, I), vmin = std::min(vmin, I);
  }
  // The vertex values are ambient and diffuse only: sum(C) (0.1 + 0.5 N.L), N.L = 2/sqrt(22).
  CHECK(vmax == doctest::Approx(1.4 * (0.1 + 0.5 * 2 / std::sqrt(22.0))));
  const Peak g = brightest(render(sg, make_plan(sg)));
  REQUIRE(g.i >= 0);
  CHECK(g.value <= vmax + 1e-5);  // Gouraud never exceeds its vertices
  CHECK(g.value >= vmin - 1e-5);

  j["shading"] = "phong";
  const Scene sp = parse(j);
  const Frame fp = render(sp, make_plan(sp));
  const Peak p = brightest(fp);
  REQUIRE(p.i >= 0);
  INFO("Phong peak at pixel (" << p.i << ", " << p.j << ") = " << p.value << "; Gouraud peak "
                               << g.value);
  // The peak's pixel centre is within a pixel of the reflection point (44, 48).
  CHECK(std::abs(p.i + 0.5 - 44) <= 1.0);
  CHECK(std::abs(p.j + 0.5 - 48) <= 1.0);
  // There the highlight adds about ks = 0.4 per channel: far above anything Gouraud drew.
  CHECK(p.value > g.value + 1.0);
  // E22 by a second method: N is +y everywhere and P is affine in the pixel (the quad is at one
  // depth), so each pixel must be E24 at the world point under its centre.
  int n = 0;
  for (int jj = 0; jj < fp.height; ++jj)
    for (int i = 0; i < fp.width; ++i) {
      if (!covered(fp, i, jj)) continue;
      const dvec3 want =
          e24(sp, m, m.colour, world_of(i + 0.5, jj + 0.5), dvec3(0, 1, 0), sp.camera.eye);
      INFO("pixel (" << i << ", " << jj << ")");
      CHECK(max_diff(pixel(fp, i, jj), want) < 1e-5);
      ++n;
    }
  CHECK(n == 72 * 72);  // x in [6, 78), y in [12, 84)
}

TEST_CASE(
    "shading: Phong interpolates the normal and position, normalises the normal, and applies E24 per pixel") {
  // The triangle of the Gouraud test (pixels (2, 2), (14, 4), (6, 14) at ze = 2), now Phong, with
  // its own unit normals (0,0,-1), (0.6,0,-0.8), (0,0.6,-0.8). At one depth the screen weights λ
  // are the world weights, so at a pixel centre N = Σ λi Ni and P = Σ λi Pi; between the vertices
  // |N| < 1 (at the centroid |N| = |(0.6, 0.6, -2.6)/3| = 0.90), and E22 normalises it before E24.
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 16, "height": 16, "background": [0, 0, 0] },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "shading": "phong",
    "lights": [ { "type": "ambient", "intensity": [0.1, 0.1, 0.1] },
                { "type": "point", "position": [-2, 2, 0], "intensity": [0.9, 0.8, 0.7] } ],
    "objects": [ { "material": { "color": [0.8, 0.6, 0.4], "ka": 1, "kd": 0.7, "ks": 0.3, "n": 4 },
                   "vertices": [[-1.5, 1.5, 2], [1.5, 1, 2], [-0.5, -1.5, 2]],
                   "normals": [[0, 0, -1], [0.6, 0, -0.8], [0, 0.6, -0.8]],
                   "faces": [[0, 1, 2]] } ] })");
  const Scene s = parse(j);
  const Material& m = s.objects[0].material;
  const dvec3 P[3] = {{-1.5, 1.5, 2}, {1.5, 1, 2}, {-0.5, -1.5, 2}};
  const dvec3 N[3] = {{0, 0, -1}, {0.6, 0, -0.8}, {0, 0.6, -0.8}};
  const double sx[3] = {2, 14, 6}, sy[3] = {2, 4, 14};
  const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
  const Frame f = render(s, make_plan(s));
  int checked = 0;
  double shortest = 1;
  for (int jj = 0; jj < 16; ++jj)
    for (int i = 0; i < 16; ++i) {
      if (!covered(f, i, jj)) continue;
      const double x = i + 0.5, y = jj + 0.5;
      double l[3];
      for (int k = 0; k < 3; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        l[k] = ((sx[b] - sx[a]) * (y - sy[a]) - (x - sx[a]) * (sy[b] - sy[a])) / area;
      }
      const dvec3 n = l[0] * N[0] + l[1] * N[1] + l[2] * N[2],
                  p = l[0] * P[0] + l[1] * P[1] + l[2] * P[2];
      shortest = std::min(shortest, glm::length(n));
      const dvec3 want = e24(s, m, m.colour, p, glm::normalize(n), s.camera.eye);
      INFO("pixel (" << i << ", " << jj << ") want " << str(want) << " got "
                     << str(pixel(f, i, jj)));
      CHECK(max_diff(pixel(f, i, jj), want) < 1e-6);
      ++checked;
    }
  CHECK(checked > 40);
  CHECK(shortest < 0.95);  // the normalisation mattered somewhere
}

// ---------------------------------------------------------------------------------------------
// 4. E26 by hand on a 4 x 1 image.

TEST_CASE("shading: perspective-correct interpolation (E26) against affine, by hand") {
  // The screen triangle A (1, 0.5), B (3, 0), C (3, 1), attribute u = 1, 2, 4, 1/w = 1, 2, 2.
  // Row 0's centre line y = 1/2 passes through A and halfway up BC; the span runs from x = 1 to
  // x = 3 and covers the centres 1.5 and 2.5 (pixels 1 and 2).
  // Screen weights (by the symmetry in y, λB = λC; x = λA 1 + (1 - λA) 3):
  //   at (1.5, 0.5): 3 - 2 λA = 1.5, λ = (0.75, 0.125, 0.125)
  //   at (2.5, 0.5): 3 - 2 λA = 2.5, λ = (0.25, 0.375, 0.375)
  // Affine: 0.75*1 + 0.125*2 + 0.125*4 = 1.5;   0.25*1 + 0.375*2 + 0.375*4 = 2.5.
  // E26: u/w = (1, 4, 8).
  //   at 1.5: (0.75*1 + 0.125*4 + 0.125*8) / (0.75*1 + 0.125*2 + 0.125*2) = 2.25 / 1.25 = 1.8
  //   at 2.5: (0.25*1 + 0.375*4 + 0.375*8) / (0.25*1 + 0.375*2 + 0.375*2) = 4.75 / 1.75 = 19/7
  ScreenOut screen;
  screen.layout.uv = screen.layout.add(2);
  screen.vertices = {{1, 0.5, 0.5, 1.0}, {3, 0, 0.5, 2.0}, {3, 1, 0.5, 2.0}};
  screen.attributes = {1, 0, 2, 0, 4, 0};  // (u, v) per vertex, v = 0
  screen.close(0);
  Scene s;
  s.width = 4, s.height = 1;
  struct Want {
    Interpolation mode;
    double at1, at2;
  };
  for (const Want& w :
       {Want{Interpolation::Perspective, 1.8, 19.0 / 7.0}, Want{Interpolation::Affine, 1.5, 2.5}}) {
    CAPTURE(to_string(w.mode));
    s.interpolation = w.mode;
    const RasterOut r = raster_stage(s, screen, nullptr);
    CHECK(r.perspective == (w.mode == Interpolation::Perspective));
    CHECK(r.stride == (w.mode == Interpolation::Perspective ? 3 : 2));
    REQUIRE(r.spans.size() == 1);  // the pixels are covered at all
    const Span& sp = r.spans[0];
    CHECK(sp.y == 0);
    CHECK(sp.first == 1);
    CHECK(sp.last == 2);
    CHECK(sp.xa == 1.0);
    CHECK(sp.xb == 3.0);
    double v[4] = {};
    interpolate_at(r, 0, 1, v);
    CHECK(v[0] == doctest::Approx(w.at1).epsilon(1e-14));
    CHECK(v[1] == 0.0);
    interpolate_at(r, 0, 2, v);
    CHECK(v[0] == doctest::Approx(w.at2).epsilon(1e-14));
    CHECK(v[1] == 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Normals: E7 under a non-uniform scale, E23 at a cube corner.

TEST_CASE(
    "shading: normals by (M3^-1)^T stay perpendicular to a squashed sphere, by M3 they do not") {
  // A UV sphere of radius 1 (poles and 5 rings of 8), its own normals = its positions, scaled
  // by (1, 1, 0.1). A tangent moves with M3 = diag(1, 1, 0.1); the normal with
  // (M3^-1)^T = diag(1, 1, 10). Two tangents per vertex: T1 = n x a (a = z, or x near the z
  // poles of the axis), T2 = n x T1.
  ojson verts = ojson::array(), faces = ojson::array();
  const int rings = 5, slices = 8;
  std::vector<dvec3> model;
  model.push_back({0, 1, 0});
  for (int r = 1; r <= rings; ++r)
    for (int k = 0; k < slices; ++k) {
      const double th = r * std::numbers::pi / (rings + 1), ph = 2 * std::numbers::pi * k / slices;
      model.push_back({std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)});
    }
  model.push_back({0, -1, 0});
  for (const dvec3& v : model) verts.push_back({v.x, v.y, v.z});
  auto ring = [&](int r, int k) { return 1 + (r - 1) * slices + (k % slices); };
  const int south = int(model.size()) - 1;
  for (int k = 0; k < slices; ++k) {
    faces.push_back({0, ring(1, k + 1), ring(1, k)});
    for (int r = 1; r < rings; ++r) {
      faces.push_back({ring(r, k), ring(r, k + 1), ring(r + 1, k + 1)});
      faces.push_back({ring(r, k), ring(r + 1, k + 1), ring(r + 1, k)});
    }
    faces.push_back({ring(rings, k), ring(rings, k + 1), south});
  }
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "camera": { "eye": [0, 0, -5], "target": [0, 0, 0], "up": [0, 1, 0] },
    "shading": "phong",
    "lights": [ { "type": "ambient", "intensity": [0.2, 0.2, 0.2] } ],
    "objects": [ { "transform": [ { "scale": [1, 1, 0.1] } ] } ] })");
  j["objects"][0]["vertices"] = verts;
  j["objects"][0]["normals"] = verts;
  j["objects"][0]["faces"] = faces;
  const Scene s = parse(j);
  const Plan plan = make_plan(s);
  REQUIRE(plan.vertex_normals);
  const TraceFilter all;
  WorldWitness seen(all);
  const WorldOut w = world_stage(s, plan, &seen);  // traced: the normals are kept to be shown
  REQUIRE(w.vertex_normals.size() == model.size());
  // Untraced, the mesh brings its own normals, so none is kept: each is made where Phong's N
  // slot takes it (E7), the same values.
  const WorldOut quick = world_stage(s, plan, nullptr);
  CHECK(quick.vertex_normals.empty());
  const Attributes& slots = plan.attributes;
  REQUIRE(slots.N >= 0);
  const dmat3 M3(1.0, 0, 0, 0, 1.0, 0, 0, 0, 0.1);  // diag(1, 1, 0.1)
  double worst_e7 = 0, worst_plain = 0;
  for (size_t v = 0; v < model.size(); ++v) {
    const dvec3 n = model[v];
    const dvec3 a = std::abs(n.z) > 0.9 ? dvec3(1, 0, 0) : dvec3(0, 0, 1);
    const dvec3 t1 = glm::normalize(glm::cross(n, a)), t2 = glm::cross(n, t1);
    const dvec3 N = w.vertex_normals[v];
    CHECK(glm::length(N) == doctest::Approx(1.0).epsilon(1e-12));
    // By hand: (M3^-1)^T n = (nx, ny, 10 nz), normalised.
    CHECK(max_diff(N, glm::normalize(dvec3(n.x, n.y, 10 * n.z))) < 1e-12);
    const double* slot = &quick.attributes[v * slots.count + slots.N];
    CHECK(max_diff(dvec3(slot[0], slot[1], slot[2]), N) == 0);
    const dvec3 plain = glm::normalize(M3 * n);
    for (const dvec3& t : {t1, t2}) {
      const dvec3 T = glm::normalize(M3 * t);  // the tangent, carried by M
      worst_e7 = std::max(worst_e7, std::abs(glm::dot(N, T)));
      worst_plain = std::max(worst_plain, std::abs(glm::dot(plain, T)));
    }
  }
  CHECK(worst_e7 < 1e-6);
  // M3 n . M3 t = nx tx + ny ty + 0.01 nz tz = -0.99 nz tz (as n.t = 0): far from 0 off the axes.
  CHECK(worst_plain > 0.1);
}

TEST_CASE(
    "shading: E23 vertex normals are the normalised sum of the unit face normals around the vertex") {
  // The lesson cube scaled by (2, 1, 1), then turned 90 degrees about z (Rz: (x, y) -> (-y, x)).
  // Vertex 6 (model (1,1,1)) is shared by faces 1 (z = +1), 3 (x = +1) and 4 (y = +1): their unit
  // world normals are +z -> (0,0,1), +x -> (0,1,0), +y -> (-1,0,0); the sum is (-1, 1, 1), so
  // Nv = (-1, 1, 1)/sqrt 3. Vertex 0 (model (-1,-1,-1)), faces 0, 2, 5 (-z, -x, -y):
  // (0,0,-1) + (0,-1,0) + (1,0,0) -> Nv = (1, -1, -1)/sqrt 3. (Summing the unnormalised Newell
  // normals instead would weigh the faces by area, 8 : 4 : 8 here, and give another direction.)
  ojson cube = cube_object();
  cube["transform"] = ojson::parse(R"([{"scale": [2, 1, 1]}, {"rotate_z": 90}])");
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "camera": { "eye": [0, 0, -8], "target": [0, 0, 0], "up": [0, 1, 0] },
    "shading": "gouraud",
    "lights": [ { "type": "point", "position": [0, 0, -8] } ],
    "objects": [] })");
  j["objects"].push_back(cube);
  const Scene s = parse(j);
  const Plan plan = make_plan(s);
  REQUIRE(plan.vertex_normals);
  const WorldOut w = world_stage(s, plan, nullptr);
  REQUIRE(w.vertex_normals.size() == 8);
  const double r3 = 1 / std::sqrt(3.0);
  CHECK(max_diff(w.positions[6], dvec3(-1, 2, 1)) < 1e-12);  // Rz (2, 1, 1) = (-1, 2, 1)
  CHECK(max_diff(w.vertex_normals[6], dvec3(-r3, r3, r3)) < 1e-12);
  CHECK(max_diff(w.vertex_normals[0], dvec3(r3, -r3, -r3)) < 1e-12);
  // And the face normals that went into the sum, by hand.
  CHECK(max_diff(w.face_normals[1], dvec3(0, 0, 1)) < 1e-12);
  CHECK(max_diff(w.face_normals[3], dvec3(0, 1, 0)) < 1e-12);
  CHECK(max_diff(w.face_normals[4], dvec3(-1, 0, 0)) < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// 6. Texture lookup.

TEST_CASE(
    "shading: nearest and bilinear sampling on a 2 x 2 texture, uv (0,0) at the bottom left") {
  // x = 2u, y = 2(1 - v) in texels, column from the left, row from the top. Texel (c, r) has its
  // centre at (c + 1/2, r + 1/2): BL at uv (0.25, 0.25), BR (0.75, 0.25), TL (0.25, 0.75),
  // TR (0.75, 0.75).
  SUBCASE("nearest") {
    const Texture t = two_by_two(Sampling::Nearest);
    CHECK(same(sample(t, {0.25, 0.25}), kBL));
    CHECK(same(sample(t, {0.75, 0.25}), kBR));
    CHECK(same(sample(t, {0.25, 0.75}), kTL));
    CHECK(same(sample(t, {0.75, 0.75}), kTR));
    // Near the edges of the squares: each stays in its own texel.
    CHECK(same(sample(t, {0.01, 0.01}), kBL));
    CHECK(same(sample(t, {0.49, 0.49}), kBL));
    CHECK(same(sample(t, {0.51, 0.01}), kBR));
    CHECK(same(sample(t, {0.01, 0.51}), kTL));
    CHECK(same(sample(t, {0.99, 0.99}), kTR));
    // The image repeats: u = 1.25 is u = 0.25; u = -0.25 is u = 0.75; v = -0.25 is v = 0.75.
    CHECK(same(sample(t, {1.25, 0.25}), kBL));
    CHECK(same(sample(t, {-0.25, 0.25}), kBR));
    CHECK(same(sample(t, {0.25, -0.25}), kTL));
    CHECK(same(sample(t, {2.75, 3.75}), kTR));
  }
  SUBCASE("bilinear") {
    const Texture t = two_by_two(Sampling::Bilinear);
    auto near = [](const dvec3& a, const dvec3& b) { return max_diff(a, b) < 1e-6; };
    // At a texel centre: that texel exactly.
    CHECK(near(sample(t, {0.25, 0.25}), kBL));
    CHECK(near(sample(t, {0.75, 0.25}), kBR));
    CHECK(near(sample(t, {0.25, 0.75}), kTL));
    CHECK(near(sample(t, {0.75, 0.75}), kTR));
    // Halfway between two centres: their mean. (BL + BR)/2 = (0.1, 0.2, 0.8).
    CHECK(near(sample(t, {0.5, 0.25}), dvec3(0.1, 0.2, 0.8)));
    // (TL + BL)/2 = (0.5, 0, 0.5).
    CHECK(near(sample(t, {0.25, 0.5}), dvec3(0.5, 0, 0.5)));
    // The middle of the image: the mean of all four, ((1+0+0+0.2), (0+1+0+0.4), (0+0+1+0.6))/4.
    CHECK(near(sample(t, {0.5, 0.5}), dvec3(0.3, 0.35, 0.4)));
    // A quarter of the way from BL's centre to BR's: x = 0.75, weights 0.75 BL + 0.25 BR =
    // (0.05, 0.1, 0.75 + 0.15) = (0.05, 0.1, 0.9).
    CHECK(near(sample(t, {0.375, 0.25}), dvec3(0.05, 0.1, 0.9)));
    // At the image's edge the neighbour wraps around: u = 0 is halfway between column 1 (the
    // wrapped left neighbour) and column 0: (BR + BL)/2 again; v = 1 is halfway between the top
    // row and the wrapped bottom row: (TL + BL)/2; uv (0, 0), the bottom-left corner, is the
    // corner of all four: their mean.
    CHECK(near(sample(t, {0.0, 0.25}), dvec3(0.1, 0.2, 0.8)));
    CHECK(near(sample(t, {1.0, 0.25}), dvec3(0.1, 0.2, 0.8)));
    CHECK(near(sample(t, {0.25, 1.0}), dvec3(0.5, 0, 0.5)));
    CHECK(near(sample(t, {0.0, 0.0}), dvec3(0.3, 0.35, 0.4)));
  }
  SUBCASE("surface_colour takes the texel where there is a texture") {
    Material m;
    m.colour = dvec3(0.5, 0.5, 0.5);
    m.texture = std::make_shared<const Texture>(two_by_two(Sampling::Nearest));
    CHECK(same(surface_colour(m, {0.75, 0.25}), kBR));
  }
}

TEST_CASE(
    "shading: a checker texture from the scene has square (0, 0) at the bottom left in the first colour") {
  // squares 2, size 4: 2 x 2 texels per square; square (column, row-from-bottom) (0, 0) is the
  // first colour, (1, 0) and (0, 1) the second, (1, 1) the first.
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "objects": [ { "material": { "texture": { "checker": { "squares": 2, "size": 4,
                                                            "colours": [[1, 0.5, 0], [0, 0.25, 1]] },
                                              "sampling": "nearest" } },
                   "vertices": [[0, 0, 2], [0, 1, 2], [1, 0, 2]], "uv": [[0, 0], [0, 1], [1, 0]],
                   "faces": [[0, 1, 2]] } ] })");
  const Scene s = parse(j);
  REQUIRE(s.objects[0].material.texture);
  const Texture& t = *s.objects[0].material.texture;
  CHECK(t.width == 4);
  CHECK(t.height == 4);
  CHECK(t.sampling == Sampling::Nearest);
  const dvec3 first(1, 0.5, 0), second(0, 0.25, 1);
  CHECK(sample(t, {0.1, 0.1}) == first);
  CHECK(sample(t, {0.9, 0.1}) == second);
  CHECK(sample(t, {0.1, 0.9}) == second);
  CHECK(sample(t, {0.9, 0.9}) == first);
  // Texel row 3 (the image's bottom row), column 0 is in square (0, 0): the first colour.
  CHECK(dvec3(t.rgb[(3 * 4 + 0) * 3], t.rgb[(3 * 4 + 0) * 3 + 1], t.rgb[(3 * 4 + 0) * 3 + 2]) ==
        first);
}

TEST_CASE("shading: a PNG texture is read with row 0 at the top, values k/255") {
  // A 3 x 2 PNG written here with OpenImageIO, 8 bits per channel, rows top first:
  //   row 0:  (255, 0, 0)    (0, 255, 0)    (0, 0, 255)
  //   row 1:  (51, 102, 153) (204, 0, 255)  (255, 255, 255)
  // read back as k / 255 (51/255 = 0.2, 102/255 = 0.4, 153/255 = 0.6, 204/255 = 0.8).
  Scratch scratch("png");
  const std::string path = (scratch.dir / "tiny.png").string();
  const unsigned char px[2][3][3] = {{{255, 0, 0}, {0, 255, 0}, {0, 0, 255}},
                                     {{51, 102, 153}, {204, 0, 255}, {255, 255, 255}}};
  test::write_image(path, 3, 2, 3, &px[0][0][0]);
  ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "objects": [ { "material": { "texture": { "sampling": "nearest" } },
                   "vertices": [[0, 0, 2], [0, 1, 2], [1, 0, 2]], "uv": [[0, 0], [0, 1], [1, 0]],
                   "faces": [[0, 1, 2]] } ] })");
  j["objects"][0]["material"]["texture"]["file"] = path;  // absolute: base_dir does not matter
  const Scene s = parse(j);
  REQUIRE(s.objects[0].material.texture);
  const Texture& t = *s.objects[0].material.texture;
  REQUIRE(t.width == 3);
  REQUIRE(t.height == 2);
  REQUIRE(t.rgb.size() == 18);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) {
      CAPTURE(r);
      CAPTURE(c);
      const dvec3 want(px[r][c][0] / 255.0, px[r][c][1] / 255.0, px[r][c][2] / 255.0);
      for (int k = 0; k < 3; ++k)
        CHECK(t.rgb[(r * 3 + c) * 3 + k] == doctest::Approx(want[k]).epsilon(1e-6));
      // Nearest at the texel's centre, uv = ((c + 1/2)/3, 1 - (r + 1/2)/2): v = 0.75 is row 0.
      CHECK(max_diff(sample(t, {(c + 0.5) / 3, 1 - (r + 0.5) / 2}), want) < 1e-6);
    }
  // uv near (0, 0) is the bottom-left texel, (51, 102, 153).
  CHECK(max_diff(sample(t, {0.01, 0.01}), dvec3(0.2, 0.4, 0.6)) < 1e-6);
}

TEST_CASE(
    "shading: nearest sampling at v = 0 exactly gives the bottom row, as it does the left column at u = 0") {
  // The texture's own convention: uv (0, 0) is the bottom-left corner. A texel's square is
  // half-open toward larger coordinates, as u shows: u = 0 is column 0 and u = 0.5 column 1. The
  // same for v, measured from the bottom: v = 0 is the bottom row (v in [0, 0.5)), v = 0.5 the top
  // row (v in [0.5, 1)). sample() floors y = (1 - v) H, measured from the top, which puts each
  // boundary in the row above instead: v = 0 -> y = 2 -> row 2, wrapped to row 0, the top.
  const Texture t = two_by_two(Sampling::Nearest);
  CHECK(same(sample(t, {0.0, 0.25}), kBL));  // passes: u = 0 is the left column
  CHECK(same(sample(t, {0.5, 0.25}), kBR));  // passes: u = 0.5 is the right column
  CHECK(same(sample(t, {0.25, 0.0}), kBL));  // v = 0: the bottom row
  CHECK(same(sample(t, {0.0, 0.0}), kBL));   // uv (0, 0): the bottom-left texel
  CHECK(same(sample(t, {0.25, 0.5}), kTL));  // v = 0.5: the top row
}

// ---------------------------------------------------------------------------------------------
// 7. E13: attributes of the clipper's new vertices.

TEST_CASE("shading: E13 gives a new vertex the attributes at the same t as its position") {
  // Attributes (I r, g, b, u, v) at A, B, C:
  //   A (0.1, 0.2, 0.3, 0, 0)   B (0.9, 0.5, 0.7, 1, 0.5)   C (0.3, 0.8, 0.05, 0.25, 1)
  const std::vector<std::vector<double>> attr = {
      {0.1, 0.2, 0.3, 0, 0}, {0.9, 0.5, 0.7, 1, 0.5}, {0.3, 0.8, 0.05, 0.25, 1}};
  auto check_crossing = [](const ojson& x, uint32_t from, uint32_t to, double t,
                           const std::vector<double>& a) {
    CHECK(x["edge"][0] == from);
    CHECK(x["edge"][1] == to);
    CHECK(x["t"].get<double>() == doctest::Approx(t).epsilon(1e-15));
    // Named as the plan's slots: I (r, g, b) then uv (u, v).
    REQUIRE(x["attributes"]["I"].size() == 3);
    REQUIRE(x["attributes"]["uv"].size() == 2);
    for (size_t k = 0; k < 3; ++k)
      CHECK(x["attributes"]["I"][k].get<double>() == doctest::Approx(a[k]).epsilon(1e-12));
    for (size_t k = 0; k < 2; ++k)
      CHECK(x["attributes"]["uv"][k].get<double>() == doctest::Approx(a[3 + k]).epsilon(1e-12));
  };

  SUBCASE("the near plane") {
    // Eye points A (0, 0, 1.5), B (0.2, 0, 0.5), C (-0.5, 0.5, 1.25); clip (x, y, 2ze - 2, ze):
    //   A (0, 0, 1, 1.5)   B (0.2, 0, -1, 0.5)   C (-0.5, 0.5, 0.5, 1.25)
    // Near boundary b = z: A 1, B -1, C 0.5; every other boundary is positive (B: w+x 0.7,
    // w-x 0.3, w+-y 0.5, w-z 1.5; C: 0.75, 1.75, 1.75, 0.75, 0.75). Sutherland-Hodgman keeps A,
    // adds a vertex on A->B, one on B->C (walked from its inside end C), keeps C.
    //   A->B: t = 1 / (1 - -1) = 0.5:   p = (0.1, 0, 0, 1)
    //         a = A + 0.5 (B - A) = (0.5, 0.35, 0.5, 0.5, 0.25)
    //   C->B: t = 0.5 / (0.5 - -1) = 1/3:   p = (-0.5 + 0.7/3, 0.5 - 0.5/3, 0, 1.25 - 0.75/3)
    //         a = C + (B - C)/3
    //           = (0.3 + 0.6/3, 0.8 - 0.3/3, 0.05 + 0.65/3, 0.25 + 0.75/3, 1 - 0.5/3)
    //           = (0.5, 0.7, 0.2666..., 0.5, 0.8333...)
    const ClipResult r = clip_triangle({{0, 0, 1.5}, {0.2, 0, 0.5}, {-0.5, 0.5, 1.25}}, attr);
    REQUIRE(r.out.size() == 1);
    REQUIRE(r.out.offsets[1] == 4);
    const std::vector<double> ab = {0.5, 0.35, 0.5, 0.5, 0.25};
    const std::vector<double> cb = {0.5, 0.7, 0.05 + 0.65 / 3, 0.5, 1 - 0.5 / 3};
    check_vertex(r.out, 0, {0, 0, 1, 1.5}, attr[0]);
    check_vertex(r.out, 1, {0.1, 0, 0, 1}, ab);
    check_vertex(r.out, 2, {-0.5 + 0.7 / 3, 0.5 - 0.5 / 3, 0, 1.25 - 0.75 / 3}, cb);
    check_vertex(r.out, 3, {-0.5, 0.5, 0.5, 1.25}, attr[2]);
    REQUIRE(r.record["planes"].size() == 1);
    CHECK(r.record["planes"][0]["plane"] == "near");
    const ojson& x = r.record["planes"][0]["crossings"];
    REQUIRE(x.size() == 2);
    check_crossing(x[0], 0, 1, 0.5, ab);
    check_crossing(x[1], 2, 1, 1.0 / 3, cb);
  }
  SUBCASE("inside every plane: passed whole, its values the world's, not copied") {
    // Eye points (0, 0, 1.5), (0.2, 0, 1.5), (0, 0.2, 1.5): clip (x, y, 1, 1.5), every boundary
    // positive (z = 1, w - z = 0.5, w -+ x and w -+ y >= 1.3). The polygon keeps the world's three
    // vertices, and a vertex's values are stored once: read where the world stage put them.
    const ClipResult r = clip_triangle({{0, 0, 1.5}, {0.2, 0, 1.5}, {0, 0.2, 1.5}}, attr);
    REQUIRE(r.out.size() == 1);
    const auto corners = r.out.corners(0);
    REQUIRE(corners.size() == 3);
    for (uint32_t i = 0; i < 3; ++i) {
      CHECK(corners[i] == i);
      CHECK(r.out.attributes_of(i) == &r.world->attributes[i * attr[i].size()]);
      check_vertex(r.out, i, {0.2 * (i == 1), 0.2 * (i == 2), 1, 1.5}, attr[i]);
    }
    CHECK(r.out.attributes.empty());
  }
  SUBCASE("the right plane") {
    // Eye points A (0, 0, 1.5), B (2, 0, 1.5), C (-0.5, 0.5, 1.5); clip A (0, 0, 1, 1.5),
    // B (2, 0, 1, 1.5), C (-0.5, 0.5, 1, 1.5). Right boundary w - x: A 1.5, B -0.5, C 2; the others
    // are positive (near z = 1, far w - z = 0.5, left w + x 1.5 / 3.5 / 1, w -+ y >= 1).
    //   A->B: t = 1.5 / (1.5 + 0.5) = 0.75:  p = (1.5, 0, 1, 1.5)
    //         a = A + 0.75 (B - A) = (0.1 + 0.6, 0.2 + 0.225, 0.3 + 0.3, 0.75, 0.375)
    //   C->B: t = 2 / (2 + 0.5) = 0.8:       p = (-0.5 + 0.8*2.5, 0.5 - 0.8*0.5, 1, 1.5)
    //                                          = (1.5, 0.1, 1, 1.5)
    //         a = C + 0.8 (B - C) = (0.3 + 0.48, 0.8 - 0.24, 0.05 + 0.52, 0.25 + 0.6, 1 - 0.4)
    const ClipResult r = clip_triangle({{0, 0, 1.5}, {2, 0, 1.5}, {-0.5, 0.5, 1.5}}, attr);
    REQUIRE(r.out.size() == 1);
    REQUIRE(r.out.offsets[1] == 4);
    const std::vector<double> ab = {0.7, 0.425, 0.6, 0.75, 0.375};
    const std::vector<double> cb = {0.78, 0.56, 0.57, 0.85, 0.6};
    check_vertex(r.out, 0, {0, 0, 1, 1.5}, attr[0]);
    check_vertex(r.out, 1, {1.5, 0, 1, 1.5}, ab);
    check_vertex(r.out, 2, {1.5, 0.1, 1, 1.5}, cb);
    check_vertex(r.out, 3, {-0.5, 0.5, 1, 1.5}, attr[2]);
    REQUIRE(r.record["planes"].size() == 1);
    CHECK(r.record["planes"][0]["plane"] == "right");
    const ojson& x = r.record["planes"][0]["crossings"];
    REQUIRE(x.size() == 2);
    check_crossing(x[0], 0, 1, 0.75, ab);
    check_crossing(x[1], 2, 1, 0.8, cb);
  }
}

// ---------------------------------------------------------------------------------------------
// 8. The reduced plan against the full plan on the shading lessons.

TEST_CASE("shading: the reduced plan draws the shading lessons exactly as the full plan") {
  struct Lesson {
    const char* dir;
    Interpolation interpolation;
  };
  Frame affine11, perspective11;
  for (const Lesson& l :
       {Lesson{"09-gouraud", Interpolation::Affine}, Lesson{"10-phong", Interpolation::Affine},
        Lesson{"11-perspective", Interpolation::Affine},
        Lesson{"11-perspective", Interpolation::Perspective},
        Lesson{"09-gouraud", Interpolation::Perspective},
        Lesson{"10-phong", Interpolation::Perspective}}) {
    CAPTURE(l.dir);
    CAPTURE(to_string(l.interpolation));
    Scene s = load_scene(kLessons + "/" + l.dir + "/scene.json");
    s.interpolation = l.interpolation;
    const Plan reduced = make_plan(s), full = make_plan(s, PlanOptions{true});
    REQUIRE(full.full);
    // The lesson really uses what it teaches: attributes are carried to the pixels.
    const std::string dir = l.dir;
    if (dir == "09-gouraud") CHECK(reduced.attributes.I >= 0);
    if (dir == "10-phong") CHECK(reduced.attributes.N >= 0);
    if (dir == "11-perspective") CHECK(reduced.attributes.uv >= 0);
    const Frame a = render(s, reduced), b = render(s, full);
    REQUIRE(a.rgb.size() == b.rgb.size());
    CHECK(a.rgb == b.rgb);
    CHECK(a.depth == b.depth);
    int drawn = 0;
    for (float z : a.depth) drawn += z < 1.0f;
    CHECK(drawn > int(a.depth.size()) / 10);  // not a blank frame
    if (dir == "11-perspective")
      (l.interpolation == Interpolation::Affine ? affine11 : perspective11) = a;
  }
  // The interpolation knob changes lesson 11's picture, so the two comparisons are not one.
  CHECK(affine11.rgb != perspective11.rgb);
}

// ---------------------------------------------------------------------------------------------
// Bugs found (src/pipeline/world.cpp, vertex_attributes): see the report.

TEST_CASE("shading: an object the plan rejects does not disturb a drawn object's attributes") {
  // Object 0, a Phong quad in front of the camera, is drawn: the plan gives it N (3) and P (3).
  // Object 1, a Gouraud triangle behind the camera (z = -5 < 0), is trivially rejected (E12), so
  // no drawn object needs the I slot: plan.attributes.I = -1. Object 0's last vertex (3) is at
  // world (1, -1, 3), so its P slot must hold (1, -1, 3); and the reduced plan must draw what the
  // full plan draws.
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 32, "height": 32 },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "lights": [ { "type": "ambient", "intensity": [0.1, 0.1, 0.1] },
                { "type": "point", "position": [0, 0, 1], "intensity": [1, 1, 1] } ],
    "objects": [
      { "name": "drawn", "shading": "phong", "material": { "ks": 0.5, "n": 10 },
        "vertices": [[-1, -1, 3], [-1, 1, 3], [1, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2, 3]] },
      { "name": "behind", "shading": "gouraud",
        "vertices": [[0, 1, -5], [1, -1, -5], [-1, -1, -5]], "faces": [[0, 1, 2]] } ] })");
  const Scene s = parse(j);
  const Plan reduced = make_plan(s);
  REQUIRE(reduced.object_clip[1] == ObjectClip::Reject);
  REQUIRE(reduced.attributes.I == -1);
  REQUIRE(reduced.attributes.P >= 0);
  const WorldOut w = world_stage(s, reduced, nullptr);
  const double* P = &w.attributes[3 * reduced.attributes.count + reduced.attributes.P];
  INFO("object 0 vertex 3: P slot " << str(dvec3(P[0], P[1], P[2])));
  CHECK(max_diff(dvec3(P[0], P[1], P[2]), dvec3(1, -1, 3)) == 0);
  CHECK(render(s, reduced).rgb == render(s, make_plan(s, PlanOptions{true})).rgb);
}

TEST_CASE(
    "shading: a rejected Gouraud object beside a drawn textured one does not crash the world stage") {
  // Object 0 is drawn flat with a texture (the plan carries uv only, and computes no vertex
  // normals: plan.vertex_normals is false); object 1, Gouraud and lit, lies behind the camera and
  // is rejected. The world stage must still run. It is run in a child process, so that an
  // invalid memory access fails this check instead of ending the test runner.
  const ojson j = ojson::parse(R"({
    "pipetrace": 1,
    "image": { "width": 16, "height": 16 },
    "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
    "lights": [ { "type": "ambient", "intensity": [0.5, 0.5, 0.5] },
                { "type": "point", "position": [0, 0, 1], "intensity": [1, 1, 1] } ],
    "objects": [
      { "name": "drawn", "shading": "flat",
        "material": { "texture": { "checker": { "squares": 2, "size": 2 } } },
        "vertices": [[-1, -1, 3], [-1, 1, 3], [1, 1, 3], [1, -1, 3]], "uv": [[0, 0], [0, 1], [1, 1], [1, 0]],
        "faces": [[0, 1, 2, 3]] },
      { "name": "behind", "shading": "gouraud",
        "vertices": [[0, 1, -5], [1, -1, -5], [-1, -1, -5]], "faces": [[0, 1, 2]] } ] })");
  const Scene s = parse(j);
  const Plan reduced = make_plan(s);
  REQUIRE(reduced.object_clip[1] == ObjectClip::Reject);
  REQUIRE_FALSE(reduced.vertex_normals);
  REQUIRE(reduced.attributes.count > 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // Doctest's crash handlers would report the child's crash as the runner's: restore defaults.
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) std::signal(sig, SIG_DFL);
    const WorldOut w = world_stage(s, reduced, nullptr);
    // The drawn quad's uv must be its own, as written in the scene.
    for (int v = 0; v < 4; ++v) {
      const double* uv = &w.attributes[v * reduced.attributes.count + reduced.attributes.uv];
      if (uv[0] != s.objects[0].uv[v].x || uv[1] != s.objects[0].uv[v].y) ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  INFO(
      "child: " << (WIFEXITED(status)
                        ? "exit " + std::to_string(WEXITSTATUS(status))
                        : "signal " + std::to_string(WIFSIGNALED(status) ? WTERMSIG(status) : -1)));
  CHECK(WIFEXITED(status));
  CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
}
