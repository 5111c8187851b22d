// The lecture's matrices (E2-E8, E10, E14, E15), each checked against hand arithmetic or GLM.
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/stages.h"
#include "plan/plan.h"
#include "scene/load.h"
#include "scene/transforms.h"

using namespace pt;

namespace {

constexpr double kEps = 1e-12;

// A 3x3 matrix written row by row, as the lecture writes it (GLM stores columns).
dmat3 rows3(double a, double b, double c, double d, double e, double f, double g, double h,
            double i) {
  dmat3 m;
  m[0][0] = a, m[1][0] = b, m[2][0] = c;
  m[0][1] = d, m[1][1] = e, m[2][1] = f;
  m[0][2] = g, m[1][2] = h, m[2][2] = i;
  return m;
}

void check_vec(const dvec3& got, const dvec3& want, double eps = kEps) {
  CHECK(got.x == doctest::Approx(want.x).epsilon(eps));
  CHECK(got.y == doctest::Approx(want.y).epsilon(eps));
  CHECK(got.z == doctest::Approx(want.z).epsilon(eps));
}

void check_mat3(const dmat3& got, const dmat3& want, double eps = 1e-12) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      INFO("row " << r << " col " << c);
      CHECK(std::abs(got[c][r] - want[c][r]) <= eps * (1 + std::abs(want[c][r])));
    }
}

void check_mat4(const dmat4& got, const dmat4& want, double eps = 1e-12) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      INFO("row " << r << " col " << c);
      CHECK(std::abs(got[c][r] - want[c][r]) <= eps * (1 + std::abs(want[c][r])));
    }
}

dvec3 apply(const dmat4& m, dvec3 p) { return dvec3(m * dvec4(p, 1.0)); }

Camera camera(double D, double F, double h) {
  Camera c;
  c.D = D, c.F = F, c.h = h;
  return c;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// E10, E14: the perspective matrix and the divide.

TEST_CASE("E10 E14: ze = D gives zs = 0 and the lecture's xs ys w") {
  // D = 2, F = 10, h = 0.5, a = 2. hF/(D(F-D)) = 5/16, hF/(F-D) = 5/8, h/D = 1/4.
  const dmat4 P = perspective(camera(2, 10, 0.5), 2.0);
  // (xe, ye, ze) = (1, 0.5, 2): x = xe/a = 0.5, y = 0.5, z = 5/16*2 - 5/8 = 0, w = h ze/D = 0.5.
  const dvec4 c = P * dvec4(1, 0.5, 2, 1);
  CHECK(c.x == doctest::Approx(0.5));
  CHECK(c.y == doctest::Approx(0.5));
  CHECK(std::abs(c.z) < kEps);
  CHECK(c.w == doctest::Approx(0.5));
  // E14: xs = D xe/(a h ze) = 2*1/(2*0.5*2) = 1, ys = D ye/(h ze) = 2*0.5/(0.5*2) = 1, zs = 0.
  CHECK(c.x / c.w == doctest::Approx(1.0));
  CHECK(c.y / c.w == doctest::Approx(1.0));
  CHECK(std::abs(c.z / c.w) < kEps);
}

TEST_CASE("E10 E14: ze = F gives zs = 1 and the lecture's xs ys w") {
  const dmat4 P = perspective(camera(2, 10, 0.5), 2.0);
  // (3, -1, 10): x = 3/2 = 1.5, y = -1, z = 5/16*10 - 5/8 = 50/16 - 10/16 = 2.5, w = 0.5*10/2
  // = 2.5.
  const dvec4 c = P * dvec4(3, -1, 10, 1);
  CHECK(c.x == doctest::Approx(1.5));
  CHECK(c.y == doctest::Approx(-1.0));
  CHECK(c.z == doctest::Approx(2.5));
  CHECK(c.w == doctest::Approx(2.5));
  // xs = D xe/(a h ze) = 6/10 = 0.6, ys = D ye/(h ze) = -2/5 = -0.4, zs = 1.
  CHECK(c.x / c.w == doctest::Approx(0.6));
  CHECK(c.y / c.w == doctest::Approx(-0.4));
  CHECK(c.z / c.w == doctest::Approx(1.0));
}

TEST_CASE("E14: zs between the planes is F(1 - D/ze)/(F - D)") {
  const dmat4 P = perspective(camera(2, 10, 0.5), 2.0);
  // ze = 4: zs = 10*(1 - 2/4)/8 = 0.625; z = 5/16*4 - 5/8 = 10/16, w = 0.5*4/2 = 1.
  const dvec4 c = P * dvec4(0.25, -0.75, 4, 1);
  CHECK(c.z == doctest::Approx(0.625));
  CHECK(c.w == doctest::Approx(1.0));
  CHECK(c.z / c.w == doctest::Approx(0.625));
  // xs = 2*0.25/(2*0.5*4) = 0.125, ys = 2*(-0.75)/(0.5*4) = -0.75.
  CHECK(c.x / c.w == doctest::Approx(0.125));
  CHECK(c.y / c.w == doctest::Approx(-0.75));
}

TEST_CASE("E10: every entry of the matrix is the lecture's, row by row") {
  // D = 1, F = 5, h = 2, a = 0.5: rows [2,0,0,0], [0,1,0,0], [0,0,hF/(D(F-D)) = 2.5, -hF/(F-D) =
  // -2.5], [0,0,h/D = 2,0].
  const dmat4 P = perspective(camera(1, 5, 2), 0.5);
  dmat4 want(0.0);
  want[0][0] = 2, want[1][1] = 1, want[2][2] = 2.5, want[3][2] = -2.5, want[2][3] = 2;
  check_mat4(P, want);
}

TEST_CASE(
    "E10 equals (h/D) times GLM's perspectiveLH_ZO with tan(fovy/2) = h/D, in all 16 entries") {
  // GLM: [0][0] = 1/(a tan) = D/(a h), [1][1] = D/h, [2][2] = F/(F-D), [3][2] = -FD/(F-D), [2][3]
  // = 1. Times h/D: 1/a, 1, hF/(D(F-D)), -hF/(F-D), h/D: exactly E10. So P_E10 = (h/D) P_GLM.
  struct Case {
    double D, F, h, a;
  };
  for (Case k : {Case{1, 100, 1, 1}, Case{2, 10, 0.5, 4.0 / 3.0}, Case{0.5, 20, 0.75, 1.6},
                 Case{3, 7, 4, 0.7}}) {
    CAPTURE(k.D);
    CAPTURE(k.F);
    CAPTURE(k.h);
    CAPTURE(k.a);
    const double fovy = 2 * std::atan(k.h / k.D);
    const dmat4 G = glm::perspectiveLH_ZO(fovy, k.a, k.D, k.F);
    const dmat4 P = perspective(camera(k.D, k.F, k.h), k.a);
    check_mat4(P, (k.h / k.D) * G, 1e-12);
  }
}

TEST_CASE("E10 and GLM's perspectiveLH_ZO give the same xs ys zs after the divide") {
  const double D = 2, F = 10, h = 0.5, a = 4.0 / 3.0;
  const dmat4 G = glm::perspectiveLH_ZO(2 * std::atan(h / D), a, D, F);
  const dmat4 P = perspective(camera(D, F, h), a);
  for (dvec3 p : {dvec3(1, 0.5, 2), dvec3(-3, 2, 10), dvec3(0.3, -0.7, 3.3), dvec3(5, 5, 7.5)}) {
    CAPTURE(p.x);
    CAPTURE(p.y);
    CAPTURE(p.z);
    const dvec4 c = P * dvec4(p, 1), g = G * dvec4(p, 1);
    CHECK(c.w == doctest::Approx(h / D * g.w));  // w differs by the factor h/D
    check_vec(dvec3(c) / c.w, dvec3(g) / g.w, 1e-12);
    // and E14 by hand: xs = D xe/(a h ze), ys = D ye/(h ze), zs = F(1 - D/ze)/(F - D)
    check_vec(dvec3(c) / c.w,
              dvec3(D * p.x / (a * h * p.z), D * p.y / (h * p.z), F * (1 - D / p.z) / (F - D)),
              1e-12);
  }
}

TEST_CASE("E14 E15: screen_stage divides by w and maps to pixel coordinates, row 0 at the top") {
  Scene s;
  s.width = 8, s.height = 4;
  ClipOut clip;
  clip.vertices = {{dvec4(1, -0.5, 1.5, 2)}, {dvec4(-2, 2, 0, 2)}, {dvec4(0, 0, 4, 4)}};
  clip.close(7);
  const ScreenOut out = screen_stage(s, clip);
  REQUIRE(out.vertices.size() == 3);
  CHECK(std::vector<uint32_t>(out.ids.begin(), out.ids.end()) == std::vector<uint32_t>{7});
  // (1, -0.5, 1.5, 2): xs = 0.5, ys = -0.25, zs = 0.75; px = 1.5/2*8 = 6, py = 1.25/2*4 = 2.5.
  CHECK(out.vertices[0].x == doctest::Approx(6.0));
  CHECK(out.vertices[0].y == doctest::Approx(2.5));
  CHECK(out.vertices[0].z == doctest::Approx(0.75));
  CHECK(out.vertices[0].inv_w == doctest::Approx(0.5));
  // (-2, 2, 0, 2): xs = -1, ys = 1 (top-left corner), zs = 0: px = 0, py = 0.
  CHECK(std::abs(out.vertices[1].x) < kEps);
  CHECK(std::abs(out.vertices[1].y) < kEps);
  CHECK(std::abs(out.vertices[1].z) < kEps);
  // (0, 0, 4, 4): centre of the image at the far plane: px = 4, py = 2, zs = 1.
  CHECK(out.vertices[2].x == doctest::Approx(4.0));
  CHECK(out.vertices[2].y == doctest::Approx(2.0));
  CHECK(out.vertices[2].z == doctest::Approx(1.0));
  CHECK(out.vertices[2].inv_w == doctest::Approx(0.25));
}

// ---------------------------------------------------------------------------------------------
// E7, E8: inverse by cross products and the normal matrix.

TEST_CASE("E8: inverse_by_cross_products equals glm::inverse, including a mirror") {
  std::vector<dmat3> ms = {
      rows3(2, 1, 0, 0, 3, 1, 1, 0, 4),     // det = 2*12 - 1*(-1) = 25
      rows3(-2, 1, 0, 1, 1, 0, 0, 0.5, 3),  // det = -2*3 - 1*3 = -9: a mirror
      dmat3(scaling({-1, 1, 1}) * rotation('y', 30) * scaling({1, 2, 3})),  // det = -6
      dmat3(rotation('x', 17) * rotation('z', -71) * scaling({0.5, 4, 1.5})),
  };
  CHECK(glm::determinant(ms[1]) == doctest::Approx(-9.0));
  CHECK(glm::determinant(ms[2]) == doctest::Approx(-6.0));
  for (size_t k = 0; k < ms.size(); ++k) {
    CAPTURE(k);
    const dmat3 inv = inverse_by_cross_products(ms[k]);
    check_mat3(inv, glm::inverse(ms[k]), 1e-12);
    check_mat3(inv * ms[k], dmat3(1.0), 1e-12);
  }
}

TEST_CASE("E8: the inverse of a small matrix worked by hand") {
  // M rows [[2,0,0],[0,1,1],[0,0,4]], columns m1 = (2,0,0), m2 = (0,1,0), m3 = (0,1,4).
  // m2 x m3 = (1*4 - 0*1, 0*0 - 0*4, 0*1 - 1*0) = (4,0,0)
  // m3 x m1 = (1*0 - 4*0, 4*2 - 0*0, 0*0 - 1*2) = (0,8,-2)
  // m1 x m2 = (0*0 - 0*1, 0*0 - 2*0, 2*1 - 0*0) = (0,0,2),   det = m1.(m2 x m3) = 8.
  // M^-1 = rows [(4,0,0); (0,8,-2); (0,0,2)] / 8 = [[0.5,0,0],[0,1,-0.25],[0,0,0.25]].
  // (Check: row 1 of M, [0,1,1], times column 2 of M^-1, (0,-0.25,0.25), = 0.)
  const dmat3 inv = inverse_by_cross_products(rows3(2, 0, 0, 0, 1, 1, 0, 0, 4));
  check_mat3(inv, rows3(0.5, 0, 0, 0, 1, -0.25, 0, 0, 0.25));
}

TEST_CASE("E7: normal_matrix equals transpose(inverse(M3)) and ignores translation") {
  dmat4 m = translation({5, -3, 2}) * rotation('y', 40) * scaling({1, 3, 0.5});
  m[1][0] = 0.7;  // a shear on top: row 0, column 1
  check_mat3(normal_matrix(m), glm::transpose(glm::inverse(dmat3(m))), 1e-12);
  dmat4 mirror = scaling({-1, 1, 1}) * rotation('z', 25) * translation({1, 2, 3});
  check_mat3(normal_matrix(mirror), glm::transpose(glm::inverse(dmat3(mirror))), 1e-12);
}

TEST_CASE("E7: a transformed normal stays perpendicular to a transformed tangent") {
  dmat4 m = rotation('z', 30) * scaling({1, 4, 1});
  m[2][0] = 0.5;                          // and a shear
  const dvec3 n(1, -1, 0.5), t(1, 1, 0);  // n.t = 1 - 1 + 0 = 0
  REQUIRE(glm::dot(n, t) == 0.0);
  const dvec3 n2 = normal_matrix(m) * n, t2 = dmat3(m) * t;
  CHECK(std::abs(glm::dot(n2, t2)) < 1e-12 * glm::length(n2) * glm::length(t2));
  // The naive M3 n is not perpendicular: the test would notice the wrong matrix.
  const dvec3 wrong = dmat3(m) * n;
  CHECK(std::abs(glm::dot(wrong, t2)) > 0.1 * glm::length(wrong) * glm::length(t2));
}

// ---------------------------------------------------------------------------------------------
// E2-E5: translation, scaling, rotation and their composition.

TEST_CASE("E2 E3: translation and scaling matrices") {
  check_vec(apply(translation({1, -2, 3}), {4, 5, 6}), {5, 3, 9});
  check_vec(apply(scaling({2, -1, 0.5}), {4, 5, 6}), {8, -5, 3});
  // A direction (w = 0) is not moved by a translation (E1).
  const dvec4 d = translation({1, -2, 3}) * dvec4(1, 1, 1, 0);
  CHECK(d == dvec4(1, 1, 1, 0));
}

TEST_CASE("E4: a quarter turn about z maps x to y") {
  // Rz rows [c,-s,0],[s,c,0],[0,0,1] with c = 0, s = 1: (1,0,0) -> (0,1,0).
  check_vec(apply(rotation('z', 90), {1, 0, 0}), {0, 1, 0});
  check_vec(apply(rotation('z', 90), {0, 1, 0}), {-1, 0, 0});
}

TEST_CASE("E4: a quarter turn about y maps z to x") {
  // Ry rows [c,0,s],[0,1,0],[-s,0,c] with c = 0, s = 1: (0,0,1) -> (s, 0, c) = (1,0,0).
  check_vec(apply(rotation('y', 90), {0, 0, 1}), {1, 0, 0});
  check_vec(apply(rotation('y', 90), {1, 0, 0}), {0, 0, -1});
}

TEST_CASE("E4: a quarter turn about x maps y to z") {
  // Rx rows [1,0,0],[0,c,-s],[0,s,c]: (0,1,0) -> (0, c, s) = (0,0,1).
  check_vec(apply(rotation('x', 90), {0, 1, 0}), {0, 0, 1});
  check_vec(apply(rotation('x', 90), {0, 0, 1}), {0, -1, 0});
}

TEST_CASE("E4: rotation matrices at 30 degrees have the lecture's rows") {
  const double c = std::sqrt(3.0) / 2, s = 0.5;             // cos 30, sin 30
  dmat4 rx(1.0), ry(1.0), rz(1.0);                          // [col][row]
  rx[1][1] = c, rx[2][1] = -s, rx[1][2] = s, rx[2][2] = c;  // rows [0,c,-s], [0,s,c]
  ry[0][0] = c, ry[2][0] = s, ry[0][2] = -s, ry[2][2] = c;  // rows [c,0,s], [-s,0,c]
  rz[0][0] = c, rz[1][0] = -s, rz[0][1] = s, rz[1][1] = c;  // rows [c,-s,0], [s,c,0]
  check_mat4(rotation('x', 30), rx, 1e-15);
  check_mat4(rotation('y', 30), ry, 1e-15);
  check_mat4(rotation('z', 30), rz, 1e-15);
}

TEST_CASE("E4: rotation matrices equal GLM's rotate") {
  const char axes[] = {'x', 'y', 'z'};
  const dvec3 dirs[] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int a = 0; a < 3; ++a)
    for (double deg : {30.0, -45.0, 123.0, 200.0}) {
      CAPTURE(axes[a]);
      CAPTURE(deg);
      check_mat4(rotation(axes[a], deg), glm::rotate(dmat4(1.0), glm::radians(deg), dirs[a]),
                 1e-14);
    }
}

TEST_CASE("E5: a transform list applies its first step first") {
  // [{scale 2}, {translate [1,0,0]}]: M = T S, (1,0,0) -> (2,0,0) -> (3,0,0); T first would give 4.
  const Scene s = parse_scene(R"({"pipetrace": 1, "objects": [
      {"transform": [{"scale": 2}, {"translate": [1, 0, 0]}],
       "vertices": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "faces": [[0, 1, 2]]}]})",
                              "test.json", ".");
  const std::vector<dmat4> w = world_matrices(s);
  REQUIRE(w.size() == 1);
  check_vec(apply(w[0], {1, 0, 0}), {3, 0, 0});
  check_mat4(s.objects[0].local, translation({1, 0, 0}) * scaling({2, 2, 2}));
}

TEST_CASE("E5: a child's world matrix is parent_world * local") {
  // parent: T(10,0,0); child: Rz(90); grandchild: scale 2.
  // child (1,0,0): Rz -> (0,1,0), then T -> (10,1,0)   [local * parent would give (0,11,0)]
  // grandchild (1,0,0): S -> (2,0,0), Rz -> (0,2,0), T -> (10,2,0)
  const Scene s = parse_scene(R"({"pipetrace": 1, "objects": [
      {"name": "parent", "transform": [{"translate": [10, 0, 0]}],
       "vertices": [[0, 0, 1], [1, 0, 1], [0, 1, 1]], "faces": [[0, 1, 2]],
       "children": [
         {"name": "child", "transform": [{"rotate_z": 90}],
          "vertices": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "faces": [[0, 1, 2]],
          "children": [
            {"name": "grandchild", "transform": [{"scale": 2}],
             "vertices": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "faces": [[0, 1, 2]]}]}]}]})",
                              "test.json", ".");
  REQUIRE(s.objects.size() == 3);
  CHECK(s.objects[1].parent == 0);
  CHECK(s.objects[2].parent == 1);
  const std::vector<dmat4> w = world_matrices(s);
  check_vec(apply(w[0], {1, 0, 0}), {11, 0, 0});
  check_vec(apply(w[1], {1, 0, 0}), {10, 1, 0});
  check_vec(apply(w[2], {1, 0, 0}), {10, 2, 0});
  check_mat4(w[1], translation({10, 0, 0}) * rotation('z', 90));
  check_mat4(w[2], translation({10, 0, 0}) * rotation('z', 90) * scaling({2, 2, 2}));

  // world_stage places the vertices with the same matrices.
  const WorldOut out = world_stage(s, make_plan(s), nullptr);
  REQUIRE(out.positions.size() == 9);
  check_vec(out.positions[3], {10, 1, 0});  // child's vertex 0
  check_vec(out.positions[4], {9, 0, 0});   // child's (0,1,0): Rz -> (-1,0,0), T -> (9,0,0)
  check_vec(out.positions[6], {10, 2, 0});  // grandchild's vertex 0
  // grandchild's (0,0,1): S -> (0,0,2), Rz keeps, T -> (10,0,2)
  check_vec(out.positions[8], {10, 0, 2});
}

TEST_CASE("E5: a mirrored object gets orientation -1 in world_stage") {
  const Scene s = parse_scene(R"({"pipetrace": 1, "objects": [
      {"transform": [{"scale": [-1, 1, 1]}], "vertices": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "faces": [[0, 1, 2]]},
      {"transform": [{"scale": [-1, -1, 1]}], "vertices": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "faces": [[0, 1, 2]]}]})",
                              "test.json", ".");
  const WorldOut out = world_stage(s, make_plan(s), nullptr);
  // det diag(-1,1,1) = -1 (a mirror); det diag(-1,-1,1) = +1 (a half turn about z).
  CHECK(out.orientation == std::vector<double>{-1.0, 1.0});
}

// ---------------------------------------------------------------------------------------------
// E6: the view matrix.

TEST_CASE("E6: the target lands on the +z axis at its distance, up maps to +y") {
  // C = (1,2,3), target = (4,6,3): target - C = (3,4,0), |.| = 5, N = (0.6,0.8,0).
  // up = (0,0,1): U = up x N = (0*0 - 1*0.8, 1*0.6 - 0*0, 0) = (-0.8, 0.6, 0); V = N x U = (0,0,1).
  Camera cam;
  cam.eye = {1, 2, 3}, cam.target = {4, 6, 3}, cam.up = {0, 0, 1};
  const ViewFrame f = view_matrix(cam);
  check_vec(f.N, {0.6, 0.8, 0});
  check_vec(f.U, {-0.8, 0.6, 0});
  check_vec(f.V, {0, 0, 1});
  check_vec(apply(f.matrix, cam.target), {0, 0, 5});
  check_vec(apply(f.matrix, cam.eye), {0, 0, 0});
  check_vec(dvec3(f.matrix * dvec4(cam.up, 0)), {0, 1, 0});
  // U is the viewer's right: C + U -> (1, 0, 0).
  check_vec(apply(f.matrix, cam.eye + f.U), {1, 0, 0});
}

TEST_CASE(
    "E6: an up vector not perpendicular to the view still maps into the +y half of the image") {
  // C = 0, target (0,3,4): N = (0,0.6,0.8). up = (0,1,0): U = up x N = (0.8,0,0) -> (1,0,0).
  // V = N x U = (0.6*0 - 0.8*0, 0.8*1 - 0*0, 0*0 - 0.6*1) = (0, 0.8, -0.6).
  // up in eye space = (U.up, V.up, N.up) = (0, 0.8, 0.6).
  Camera cam;
  cam.target = {0, 3, 4};
  const ViewFrame f = view_matrix(cam);
  check_vec(f.U, {1, 0, 0});
  check_vec(f.V, {0, 0.8, -0.6});
  check_vec(apply(f.matrix, cam.target), {0, 0, 5});
  check_vec(dvec3(f.matrix * dvec4(cam.up, 0)), {0, 0.8, 0.6});
  // The left-handed frame: U x V = N.
  check_vec(glm::cross(f.U, f.V), f.N);
}

TEST_CASE("E6: the matrix rows are U, V, N and -C.U, -C.V, -C.N") {
  Camera cam;
  cam.eye = {2, -1, 0.5}, cam.target = {-1, 3, 2}, cam.up = {0.2, 1, -0.3};
  const ViewFrame f = view_matrix(cam);
  // Second method: the axes by their definition, then an orthonormal frame check.
  const dvec3 N = glm::normalize(cam.target - cam.eye);
  const dvec3 U = glm::normalize(glm::cross(cam.up, N));
  const dvec3 V = glm::cross(N, U);
  dmat4 want(1.0);
  for (int k = 0; k < 3; ++k) want[k][0] = U[k], want[k][1] = V[k], want[k][2] = N[k];
  want[3][0] = -glm::dot(cam.eye, U), want[3][1] = -glm::dot(cam.eye, V),
  want[3][2] = -glm::dot(cam.eye, N);
  check_mat4(f.matrix, want, 1e-12);
  CHECK(glm::dot(f.U, f.V) == doctest::Approx(0.0));
  CHECK(glm::length(f.V) == doctest::Approx(1.0));
  check_vec(apply(f.matrix, cam.target), {0, 0, glm::length(cam.target - cam.eye)});
}
