// The accuracy reference (ray casting the true surfaces) and the error metrics.
//
// Every expected value is worked out here by hand (quadratics solved in the comments and in
// closed form below, E24 term by term) or by a second method (the projected disc of a sphere,
// the pipeline's own matrices E6/E10/E14/E15 run backwards on the ray, a pipeline render of a
// polygon scene), never copied from an earlier run.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>

#include "accuracy/metrics.h"
#include "accuracy/reference.h"
#include "plan/plan.h"
#include "run/pipeline.h"
#include "scene/surfaces.h"
#include "scene/teapot.h"
#include "scene/transforms.h"

using namespace pt;

namespace {

// The eye at the origin looking down +z, y up: eye space is world space (E6 with U, V, N = x, y,
// z).
Scene looking_down_z(int W, int H, double h) {
  Scene s;
  s.width = W, s.height = H;
  s.camera.eye = {0, 0, 0}, s.camera.target = {0, 0, 1}, s.camera.up = {0, 1, 0};
  s.camera.D = 1, s.camera.F = 100, s.camera.h = h;
  return s;
}

Object sphere(double r, dvec3 centre) {
  Object o;
  o.name = "ball";
  o.surface = Surface{};
  o.surface->kind = Surface::Sphere, o.surface->radius = r;
  o.local = translation(centre);
  return o;
}

Object patch_object(const Patch& p) {
  Object o;
  o.name = "patch";
  o.surface = Surface{};
  o.surface->kind = Surface::Bezier, o.surface->patches = {p};
  return o;
}

// A polygon object from corner lists (each polygon its own corners).
Object polygons(const std::vector<std::vector<dvec3>>& faces, dvec3 colour) {
  Object o;
  o.name = "polygons";
  o.face_offsets.push_back(0);
  for (const auto& f : faces) {
    for (const dvec3& c : f)
      o.corners.push_back(uint32_t(o.vertices.size())), o.vertices.push_back(c);
    o.face_offsets.push_back(uint32_t(o.corners.size()));
  }
  o.material.colour = colour;
  o.shading = Shading::None;
  return o;
}

bool near(const dvec3& a, const dvec3& b, double tol) { return glm::length(a - b) <= tol; }

}  // namespace

TEST_CASE("accuracy reference: the pixel ray is the one E6, E10, E14, E15 send back to the pixel") {
  // By hand: 8 x 4 image (a = 2), h = 1, D = 1, looking down +z. Pixel (6, 0)'s centre (6.5, 0.5):
  // xs = 2 * 6.5 / 8 - 1 = 0.625, ys = 1 - 2 * 0.5 / 4 = 0.75, view-plane point (0.625 * 2, 0.75,
  // 1).
  {
    Scene s = looking_down_z(8, 4, 1);
    const RayCaster rc(s);
    const Ray r = rc.pixel_ray(6.5, 0.5);
    CHECK(near(r.origin, {0, 0, 0}, 0));
    CHECK(near(r.direction, {1.25, 0.75, 1}, 1e-15));
    CHECK(r.tmin == 1);
    CHECK(r.tmax == 100);
  }
  // A second method on a tilted camera: the point at t = 2 on the ray, through the pipeline's
  // own E6 and E10 matrices, divided (E14) and put on the viewport (E15), lands on (x, y), at ze =
  // 2 D.
  Scene s = looking_down_z(8, 4, 0.7);
  s.camera.eye = {1, 2, -3}, s.camera.target = {0, 0.5, 2}, s.camera.D = 1.5, s.camera.F = 50;
  const RayCaster rc(s);
  const dmat4 view = view_matrix(s.camera).matrix, proj = perspective(s.camera, 2.0);
  for (auto [x, y] : {std::pair{0.25, 0.5}, {6.5, 0.5}, {4.0, 2.0}, {7.9, 3.9}}) {
    const Ray r = rc.pixel_ray(x, y);
    CHECK(r.tmax == doctest::Approx(50 / 1.5));
    const dvec4 eye = view * dvec4(r.origin + 2.0 * r.direction, 1.0);
    CHECK(eye.z == doctest::Approx(3.0));
    const dvec4 clip = proj * eye;
    CHECK((clip.x / clip.w + 1) / 2 * 8 == doctest::Approx(x));
    CHECK((1 - clip.y / clip.w) / 2 * 4 == doctest::Approx(y));
  }
}

TEST_CASE(
    "accuracy reference: a sphere's hit point, normal, t and depth against the quadratic solved by hand") {
  // 5 x 5, h = 0.5, D = 1, F = 100; the sphere of radius 1 at (0, 0, 3).
  Scene s = looking_down_z(5, 5, 0.5);
  s.objects.push_back(sphere(1, {0, 0, 3}));
  const ReferenceImage img = ray_cast(s, 1);
  REQUIRE(img.width == 5);
  // The centre pixel (2, 2): xs = ys = 0, the ray (0, 0, 1) meets the sphere at z = 2, t = 2,
  // normal (0, 0, -1); zs = F (1 - D/ze) / (F - D) = 100 (1 - 1/2) / 99 = 50/99.
  const size_t c = 2 * 5 + 2;
  CHECK(img.object[c] == 0);
  CHECK(img.part[c] == 0);
  CHECK(near(img.point[c], {0, 0, 2}, 1e-12));
  CHECK(near(img.normal[c], {0, 0, -1}, 1e-12));
  CHECK(img.t[c] == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(img.depth[c] == doctest::Approx(50.0 / 99.0).epsilon(1e-6));
  CHECK(img.coverage[c] == 1);
  // Pixel (3, 2): xs = 2 * 3.5 / 5 - 1 = 0.4, xe = 0.4 * 1 * 0.5 = 0.2: the ray t (0.2, 0, 1).
  // |t (0.2, 0, 1) - (0, 0, 3)|^2 = 1: 1.04 t^2 - 6 t + 8 = 0, t = (6 - sqrt(36 - 33.28)) / 2.08.
  const double t = (6 - std::sqrt(2.72)) / 2.08;
  const dvec3 p(0.2 * t, 0, t);
  const size_t q = 2 * 5 + 3;
  CHECK(img.t[q] == doctest::Approx(t).epsilon(1e-12));
  CHECK(near(img.point[q], p, 1e-12));
  CHECK(near(img.normal[q], p - dvec3(0, 0, 3), 1e-12));  // radius 1: P - centre is the unit normal
  // Pixel (0, 0): xe = -0.4, ye = 0.4; its line passes the centre at distance
  // sqrt(9 - 9 / 1.32) = 1.49 > 1: no hit, depth 1, the background.
  CHECK(img.object[0] == -1);
  CHECK(img.depth[0] == 1);
  CHECK(img.coverage[0] == 0);
}

TEST_CASE(
    "accuracy reference: a sphere scaled by a child's transform under its parent's is the ellipsoid, mirrored or not") {
  // Parent: translate (0, 0, 5); child: scale (2, 1, 1) (or (-2, 1, 1), a mirror) of the unit
  // sphere: the ellipsoid x^2/4 + y^2 + (z - 5)^2 = 1, its outside the front either way (E9).
  for (double sx : {2.0, -2.0}) {
    CAPTURE(sx);
    Scene s = looking_down_z(5, 5, 0.5);
    Object parent;
    parent.name = "parent", parent.local = translation({0, 0, 5});
    s.objects.push_back(parent);
    Object child = sphere(1, {0, 0, 0});
    child.parent = 0, child.local = scaling({sx, 1, 1});
    s.objects.push_back(child);
    const RayCaster rc(s);
    // Pixel (4, 2): xs = 2 * 4.5/5 - 1 = 0.8, xe = 0.8 * 0.5 = 0.4: the ray t (0.4, 0, 1);
    // 0.04 t^2 + (t - 5)^2 = 1: 1.04 t^2 - 10 t + 24 = 0, t = (10 - sqrt(100 - 99.84)) / 2.08
    // = 4.6154.
    const Hit h = rc.nearest(rc.pixel_ray(4.5, 2.5));
    REQUIRE(h.hit());
    CHECK(h.object == 1);
    const double t = (10 - std::sqrt(0.16)) / 2.08;
    CHECK(h.t == doctest::Approx(t).epsilon(1e-12));
    const dvec3 p(0.4 * t, 0, t);
    CHECK(near(h.point, p, 1e-12));
    // The normal is the gradient (x/4, y, z - 5), made unit: it faces the eye (negative z).
    CHECK(near(h.normal, glm::normalize(dvec3(p.x / 4, 0, p.z - 5)), 1e-12));
  }
}

TEST_CASE(
    "accuracy reference: E24 at the sphere's true normal, by hand, and each ray clamped to [0, 1]") {
  Scene s = looking_down_z(5, 5, 0.5);
  Object ball = sphere(1, {0, 0, 3});
  ball.material.colour = {0.5, 0.4, 0.2};
  ball.material.ka = 1, ball.material.kd = 0.6, ball.material.ks = 0.2, ball.material.n = 2;
  s.objects.push_back(ball);
  s.lights.push_back({Light::Ambient, {0.1, 0.1, 0.1}});
  s.lights.push_back({Light::Point, {1, 1, 1}, {0, 1, 1}});
  // At P = (0, 0, 2), N = (0, 0, -1), V = (0, 0, -1); L = (0, 1, -1)/sqrt2, N.L = 1/sqrt2;
  // R = 2 (N.L) N - L = (0, -1, -1)/sqrt2, R.V = 1/sqrt2, (R.V)^2 = 1/2.
  // I = C (ka 0.1 + kd N.L) + ks (R.V)^n = C (0.1 + 0.6/sqrt2) + 0.1.
  const double A = 0.1 + 0.6 / std::sqrt(2.0);
  const dvec3 I = dvec3(0.5, 0.4, 0.2) * A + 0.1;
  {
    const ReferenceImage img = ray_cast(s, 1);
    const size_t c = 2 * 5 + 2;
    for (int k = 0; k < 3; ++k) CHECK(img.rgb[3 * c + k] == doctest::Approx(I[k]).epsilon(1e-6));
    const RayCaster rc(s);
    const Hit h = rc.nearest(rc.pixel_ray(2.5, 2.5));
    CHECK(near(rc.colour(h), I, 1e-12));
  }
  // The point light 4 times as bright: I = C (0.1 + 2.4/sqrt2) + 0.4 = (1.2985, 1.1188, 0.7594):
  // red and green clamp to 1, blue does not.
  s.lights[1].intensity = {4, 4, 4};
  const ReferenceImage img = ray_cast(s, 1);
  const double A4 = 0.1 + 2.4 / std::sqrt(2.0);
  const size_t c = 2 * 5 + 2;
  CHECK(img.rgb[3 * c] == 1);
  CHECK(img.rgb[3 * c + 1] == 1);
  CHECK(img.rgb[3 * c + 2] == doctest::Approx(0.2 * A4 + 0.4).epsilon(1e-6));
}

TEST_CASE(
    "accuracy reference: coverage at the silhouette is the fraction of sample points inside the projected disc") {
  // Sphere r = 1 at distance 3: the line through the view-plane point (x, y, 1) misses it iff its
  // distance to the centre, sqrt(9 - 9 / (x^2 + y^2 + 1)), is over 1, i.e. iff x^2 + y^2 >= 1/8.
  // 32 x 32, h = 1: view-plane x = (px - 16) / 16, y = (16 - py) / 16. No sample lies on the
  // circle: 8 (px - 16) and 8 (16 - py) are odd at every sample, and two odd squares never sum to
  // 8^2 * 16^2 / 8 = 2048.
  Scene s = looking_down_z(32, 32, 1);
  s.objects.push_back(sphere(1, {0, 0, 3}));
  const int k = 4;
  const ReferenceImage img = ray_cast(s, k);
  int partial = 0, mismatches = 0;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 32; ++i) {
      int inside = 0;
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
          const double x = (i + (a + 0.5) / k - 16) / 16, y = (16 - (j + (b + 0.5) / k)) / 16;
          inside += x * x + y * y < 1.0 / 8;
        }
      const float cov = img.coverage[size_t(j) * 32 + i];
      mismatches += cov != float(inside) / 16;
      partial += cov > 0 && cov < 1;
    }
  CHECK(mismatches == 0);
  CHECK(partial > 20);  // the disc's radius is 5.66 pixels: about 36 pixels straddle its edge
  // Pixel (21, 15) straddles it: at its centre row y = 15.5 the edge is at x = 16 + sqrt(32 - 0.25)
  // = 21.63.
  CHECK(img.coverage[15 * 32 + 21] > 0);
  CHECK(img.coverage[15 * 32 + 21] < 1);
}

TEST_CASE("accuracy reference: rows shared among threads give the same image as one thread") {
  Scene s = looking_down_z(24, 17, 1);
  s.objects.push_back(sphere(1, {0.3, -0.2, 3}));
  s.lights.push_back({Light::Directional, {1, 1, 1}, {0, 0, 0}, {0.3, -0.5, 1}});
  const ReferenceImage one = ray_cast(s, 3, 1), two = ray_cast(s, 3, 2), three = ray_cast(s, 3, 3);
  CHECK(one.rgb == two.rgb);
  CHECK(one.rgb == three.rgb);
  CHECK(one.coverage == two.coverage);
  CHECK(one.object == two.object);
  CHECK(one.t == two.t);
}

TEST_CASE(
    "accuracy reference: a flat Bezier patch on z = 4 is hit where the plane is, and its back is culled") {
  // Control points evenly spaced give the linear patch S(u, v) = (-1 + 2v, -1 + 2u, 4) (the
  // Bernstein polynomials reproduce linear functions); du x dv = (0, 2, 0) x (2, 0, 0) = (0, 0,
  // -4), towards the eye: the front.
  Patch front, back;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      front[4 * i + j] = {-1 + 2.0 * j / 3, -1 + 2.0 * i / 3, 4};
      // u and v swapped: du x dv = (0, 0, 4)
      back[4 * i + j] = {-1 + 2.0 * i / 3, -1 + 2.0 * j / 3, 4};
    }
  Scene s = looking_down_z(16, 16, 0.3);
  s.objects.push_back(patch_object(front));
  const RayCaster rc(s);
  int hits = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const Ray r = rc.pixel_ray(i + 0.5, j + 0.5);
      const dvec3 plane = r.direction * (4 / r.direction.z);  // the plane z = 4
      const Hit h = rc.nearest(r);
      const bool inside = std::abs(plane.x) < 1 && std::abs(plane.y) < 1;
      CHECK(h.hit() == inside);
      if (!inside || !h.hit()) continue;
      ++hits;
      CHECK(near(h.point, plane, 1e-12));
      CHECK(h.t == doctest::Approx(4.0).epsilon(1e-12));
      CHECK(near(h.normal, {0, 0, -1}, 1e-12));
      CHECK(std::abs(h.uv.x - (plane.y + 1) / 2) < 1e-12);  // u along y, v along x
      CHECK(std::abs(h.uv.y - (plane.x + 1) / 2) < 1e-12);
      CHECK(h.part == 0);
    }
  // The view plane's half-width 0.3 is 1.2 at z = 4, so |x| < 1 is |xs| < 1/1.2: pixel centres
  // (i + 1/2)/8 - 1 in (-0.833, 0.833), i = 1 .. 14, in both directions.
  CHECK(hits == 14 * 14);

  // Its back to the eye: culled, nothing; with culling off, the same points, normal (0, 0, 1)
  // (the front side, facing away, as the pipeline's normals would).
  Scene b = looking_down_z(16, 16, 0.3);
  b.objects.push_back(patch_object(back));
  const RayCaster culled(b);
  const Hit none = culled.nearest(culled.pixel_ray(8.5, 8.5));
  CHECK(!none.hit());
  b.objects[0].cull = false;
  const RayCaster open(b);
  const Ray r = open.pixel_ray(8.5, 8.5);
  const Hit h = open.nearest(r);
  REQUIRE(h.hit());
  CHECK(near(h.point, r.direction * (4 / r.direction.z), 1e-12));
  CHECK(near(h.normal, {0, 0, 1}, 1e-12));
}

TEST_CASE(
    "accuracy reference: a curved patch z = 4 + u^2 + v^2 is hit where its closed form says") {
  // u^2 in cubic Bernstein form has coefficients i (i - 1) / 6 = (0, 0, 1/3, 1); so the control
  // points (-1 + 2j/3, -1 + 2i/3, 4 + a_i + a_j) give S(u, v) = (-1 + 2v, -1 + 2u, 4 + u^2 + v^2).
  const double a[4] = {0, 0, 1.0 / 3, 1};
  Patch P;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      P[4 * i + j] = {-1 + 2.0 * j / 3, -1 + 2.0 * i / 3, 4 + a[i] + a[j]};
  Scene s = looking_down_z(16, 16, 0.3);
  s.objects.push_back(patch_object(P));
  const RayCaster rc(s);
  int hits = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const Ray r = rc.pixel_ray(i + 0.5, j + 0.5);
      const double dx = r.direction.x, dy = r.direction.y;  // r.direction.z = D = 1
      // On the ray, (x, y, z) = t (dx, dy, 1): v = (t dx + 1)/2, u = (t dy + 1)/2, t = 4 + u^2 +
      // v^2: (dx^2 + dy^2)/4 t^2 + ((dx + dy)/2 - 1) t + 9/2 = 0; the nearer root, in its stable
      // form.
      const double A = (dx * dx + dy * dy) / 4, B = (dx + dy) / 2 - 1, C = 4.5;
      const double t = 2 * C / (-B + std::sqrt(B * B - 4 * A * C));
      const double u = (t * dy + 1) / 2, v = (t * dx + 1) / 2;
      const Hit h = rc.nearest(r);
      const double margin = std::min({u, v, 1 - u, 1 - v});
      if (std::abs(margin) < 1e-6) continue;  // on the patch's edge: either answer is right
      CHECK(h.hit() == (margin > 0));
      if (margin < 0 || !h.hit()) continue;
      ++hits;
      CHECK(h.t == doctest::Approx(t).epsilon(1e-10));
      CHECK(near(h.point, t * r.direction, 1e-9));
      CHECK(std::abs(h.uv.x - u) < 1e-9);
      CHECK(std::abs(h.uv.y - v) < 1e-9);
      // du x dv = (0, 2, 2u) x (2, 0, 2v) = (4v, 4u, -4).
      CHECK(near(h.normal, glm::normalize(dvec3(v, u, -1)), 1e-9));
    }
  CHECK(hits > 50);
}

TEST_CASE(
    "accuracy reference: a textured quad's uv at a pixel, affine over the fan from corner 0") {
  // The square z = 4, corners (-1,-1), (-1,1), (1,1), (1,-1) (clockwise as the eye sees it: Newell
  // (0,2,0) x (2,2,0) = (0,0,-4) points at the eye), uv (0,0), (0,1), (1,1), (0.5,0).
  Scene s = looking_down_z(8, 8, 0.25);
  Object quad = polygons({{{-1, -1, 4}, {-1, 1, 4}, {1, 1, 4}, {1, -1, 4}}}, {1, 1, 1});
  quad.uv = {{0, 0}, {0, 1}, {1, 1}, {0.5, 0}};
  auto tex = std::make_shared<Texture>();
  tex->source = "test", tex->width = 2, tex->height = 2, tex->sampling = Sampling::Nearest;
  tex->rgb = {1, 0, 0, 0, 1, 0,   // top row: red, green
              0, 0, 1, 1, 1, 0};  // bottom row: blue, yellow
  quad.material.texture = tex;
  s.objects.push_back(quad);
  const RayCaster rc(s);
  // Pixel (5, 5): xs = 2 * 5.5/8 - 1 = 0.375, ys = -0.375; view-plane (0.09375, -0.09375, 1), at
  // z = 4 the point (0.375, -0.375): below the diagonal, in triangle (c0, c2, c3):
  // (1.375, 0.625) = alpha (2, 2) + beta (2, 0), alpha = 0.3125, beta = 0.375;
  // uv = alpha (1, 1) + beta (0.5, 0) = (0.5, 0.3125).
  const Hit h = rc.nearest(rc.pixel_ray(5.5, 5.5));
  REQUIRE(h.hit());
  CHECK(h.uv.x == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(h.uv.y == doctest::Approx(0.3125).epsilon(1e-12));
  // Pixel (2, 2): the point (-0.375, 0.375), in triangle (c0, c1, c2): (0.625, 1.375) =
  // alpha (0, 2) + beta (2, 2), beta = 0.3125, alpha = 0.375; uv = (0.3125, 0.6875).
  const Hit g = rc.nearest(rc.pixel_ray(2.5, 2.5));
  REQUIRE(g.hit());
  CHECK(g.uv.x == doctest::Approx(0.3125).epsilon(1e-12));
  CHECK(g.uv.y == doctest::Approx(0.6875).epsilon(1e-12));
  // Unlit: the texel itself. Nearest: uv (0.5, 0.3125) is column floor(1.0) = 1, bottom row:
  // yellow; (0.3125, 0.6875) is column 0, top row: red.
  const ReferenceImage img = ray_cast(s, 1);
  CHECK(img.rgb[3 * (5 * 8 + 5)] == 1);
  CHECK(img.rgb[3 * (5 * 8 + 5) + 1] == 1);
  CHECK(img.rgb[3 * (5 * 8 + 5) + 2] == 0);
  CHECK(img.rgb[3 * (2 * 8 + 2)] == 1);
  CHECK(img.rgb[3 * (2 * 8 + 2) + 1] == 0);
  CHECK(img.part[2 * 8 + 2] == 0);
}

TEST_CASE(
    "accuracy compare: RMSE, maximum error, coverage and highlight of hand-made 2 x 2 images") {
  ReferenceImage ref;
  ref.width = ref.height = 2, ref.k = 1;
  ref.rgb.assign(12, 0.5f);
  ref.coverage = {1, 1, 0.25f, 0};
  ref.object.assign(4, -1), ref.part.assign(4, -1), ref.t.assign(4, INFINITY);
  Rendered ren;
  ren.width = ren.height = 2;
  ren.rgb = ref.rgb;
  ren.rgb[3 * 1] = 0.6f;  // pixel (1, 0), red, 0.1 more
  ren.coverage = {1, 0.25f, 1, 0.5f};
  ren.object.assign(4, -1), ren.part.assign(4, -1);
  const Scene scene;
  const AccuracyError e = compare(ref, ren, scene);
  // RMSE = sqrt(0.1^2 / 4) = 0.05 in red, 0 in green and blue; the maximum 0.1 in red.
  CHECK(e.rmse[0] == doctest::Approx(0.05).epsilon(1e-6));
  CHECK(e.rmse[1] == 0);
  CHECK(e.rmse[2] == 0);
  CHECK(e.rmse_mean == doctest::Approx(0.05 / 3).epsilon(1e-6));
  CHECK(e.max_abs[0] == doctest::Approx(0.1).epsilon(1e-6));
  CHECK(e.max_abs_mean == doctest::Approx(0.1 / 3).epsilon(1e-6));
  // Coverage differs by 0.75 at pixels 1 and 2 (wrong), by 0.5 at pixel 3 (not more than 1/2).
  CHECK(e.coverage_wrong == 2);
  // Highlights: the reference is 0.5 everywhere (the first pixel wins); the rendered one is
  // brightest at (1, 0), (0.6 + 0.5 + 0.5)/3.
  CHECK(e.highlight.reference.value == doctest::Approx(0.5));
  CHECK(e.highlight.reference.x == 0);
  CHECK(e.highlight.reference.y == 0);
  CHECK(e.highlight.rendered.value == doctest::Approx(1.6 / 3).epsilon(1e-6));
  CHECK(e.highlight.rendered.x == 1);
  CHECK(e.highlight.rendered.y == 0);
  CHECK(e.highlight.difference == doctest::Approx(0.1 / 3).epsilon(1e-5));
  CHECK(e.depth_order_wrong == 0);
  const ojson j = e.to_json();
  CHECK(j["coverage_wrong"] == 2);
  CHECK(j["rmse"][0].get<double>() == doctest::Approx(0.05).epsilon(1e-6));

  // Values past [0, 1] are clamped first: 1.7 against 1, and -0.2 against 0, are no error.
  ReferenceImage r2 = ref;
  Rendered n2 = ren;
  r2.rgb.assign(12, 1.f), n2.rgb.assign(12, 1.7f);
  r2.rgb[0] = 0, n2.rgb[0] = -0.2f;
  const AccuracyError e2 = compare(r2, n2, scene);
  CHECK(e2.rmse_mean == 0);
  CHECK(e2.max_abs_mean == 0);

  Rendered small = ren;
  small.width = 1;
  CHECK_THROWS_AS(compare(ref, small, scene), std::invalid_argument);
}

namespace {

// 9 x 9, h = 1: a near square z = 2, |x|, |y| < 0.9, as two triangles split along y = x (object
// 0), and a far square z = 4, |x|, |y| < 0.5 (object 1). On the view plane they cover |x| < 0.45
// and |x| < 0.125: pixel x (1 +- 0.45) 9/2 = 2.475 .. 6.525 (centres 2.5 .. 6.5) and 3.94 .. 5.06
// (only 4.5), the same in y. The diagonal y = x passes through the pixel centres (i, 8 - i).
Scene two_squares(int samples = 1) {
  Scene s = looking_down_z(9, 9, 1);
  s.objects.push_back(polygons({{{-0.9, -0.9, 2}, {-0.9, 0.9, 2}, {0.9, 0.9, 2}},
                                {{-0.9, -0.9, 2}, {0.9, 0.9, 2}, {0.9, -0.9, 2}}},
                               {1, 0.5, 0}));
  s.objects.push_back(
      polygons({{{-0.5, -0.5, 4}, {-0.5, 0.5, 4}, {0.5, 0.5, 4}, {0.5, -0.5, 4}}}, {0, 0.5, 1}));
  s.background = {0.1, 0.1, 0.1};
  if (samples > 1) s.set_samples(samples);
  return s;
}

Rendered as_rendered(const ReferenceImage& r) {
  return {r.width, r.height, r.rgb, r.coverage, r.object, r.part};
}

}  // namespace

TEST_CASE(
    "accuracy compare: depth order wrong where the far square is shown, not at the near square's seam") {
  const Scene s = two_squares();
  const ReferenceImage ref = ray_cast(s, 1);
  const size_t centre = 4 * 9 + 4, right = 4 * 9 + 6, seam = 6 * 9 + 2, corner = 0;
  REQUIRE(ref.object[centre] == 0);
  REQUIRE(ref.object[right] == 0);
  REQUIRE(ref.object[seam] == 0);
  REQUIRE(ref.object[corner] == -1);
  Rendered ren = as_rendered(ref);
  CHECK(compare(ref, ren, s).depth_order_wrong == 0);
  // The centre: the far square shown; the centre ray meets it at t = 4, behind the near one at 2.
  ren.object[centre] = 1, ren.part[centre] = 0;
  // (6, 4): the far square shown, but the ray at xs = 2 * 6.5/9 - 1 = 0.44 misses it (|x| < 0.125).
  ren.object[right] = 1, ren.part[right] = 0;
  // (2, 6): its centre is on the diagonal y = x where the near square's triangles meet; the other
  // triangle shown is hit at the same t: a seam, not a depth-order mistake.
  ren.part[seam] = 1 - ref.part[seam];
  // (0, 0): the reference hits nothing there; something shown is a coverage error, not an order
  // one.
  ren.object[corner] = 0, ren.part[corner] = 0;
  const AccuracyError e = compare(ref, ren, s);
  CHECK(e.depth_order_wrong == 1);
  REQUIRE(e.depth_order_examples.size() == 1);
  CHECK(e.depth_order_examples[0] == std::array<int, 2>{4, 4});

  // With the fragments listed: counted only where the pipeline drew the nearer (object, part)
  // there and lost it. At the centre, first without it (a gap in the geometry), then with it.
  ren.fragment_offsets.assign(82, 0);
  for (size_t p = centre + 1; p < 82; ++p) ren.fragment_offsets[p] = 1;
  ren.fragments = {{1, 0}};
  CHECK(compare(ref, ren, s).depth_order_wrong == 0);
  for (size_t p = centre + 1; p < 82; ++p) ren.fragment_offsets[p] = 2;
  ren.fragments = {{ref.object[centre], ref.part[centre]}, {1, 0}};
  CHECK(compare(ref, ren, s).depth_order_wrong == 1);
}

TEST_CASE(
    "accuracy compare: a 16-bit z-buffer that cannot tell two close squares apart shows the far one") {
  // Far square z = 50.01 drawn first, near square z = 50 second, both |x|, |y| < 10. Screen depth
  // zs = F (1 - D/ze) / (F - D) changes by F D / ((F - D) ze^2) dze = 100 / (99 * 2500) * 0.01 =
  // 4e-6 between them, under a 16-bit step 1/65535 = 1.5e-5: most pixels round both to the same
  // value, and E19's z < Z keeps the first drawn, the far square. In float32 (steps of 6e-8 near 1)
  // the near square wins everywhere. The reference tells the near one by t, 50 against 50.01.
  Scene s = looking_down_z(16, 16, 0.1);
  s.objects.push_back(polygons(
      {{{-10, -10, 50.01}, {-10, 10, 50.01}, {10, 10, 50.01}, {10, -10, 50.01}}}, {0, 0, 1}));
  s.objects.push_back(
      polygons({{{-10, -10, 50}, {-10, 10, 50}, {10, 10, 50}, {10, -10, 50}}}, {1, 0, 0}));
  const ReferenceImage ref = ray_cast(s, 1);
  // half-width 0.1 at 50 is 5: the squares fill the view
  for (int32_t o : ref.object) REQUIRE(o == 1);
  Recorder off;
  {
    const RunResult run = run_pipeline(s, make_plan(s), off);
    CHECK(compare(ref, rendered_from(s, run, 1), s).depth_order_wrong == 0);
  }
  s.depth_format = DepthFormat::Unorm16;
  const RunResult run = run_pipeline(s, make_plan(s), off);
  const Rendered ren = rendered_from(s, run, 1);
  int far_shown = 0;
  for (int32_t o : ren.object) far_shown += o == 0;
  const AccuracyError e = compare(ref, ren, s);
  CHECK(far_shown > 128);
  // every such pixel, since the near square was drawn there and lost
  CHECK(e.depth_order_wrong == far_shown);
  CHECK(e.rmse[0] > 0.5);  // red expected, blue shown
}

TEST_CASE(
    "accuracy rendered_from: a pipeline render of polygons agrees with the reference, 1 and 4 samples per pixel") {
  // Flat, unlit polygons: the pipeline's colours are exact, so the only differences could be
  // coverage. No square's edge passes through a sample point (edges at pixel x 2.475, 6.525, 3.94,
  // 5.06 and the same in y; 4.95, 13.05, 7.875, 10.125 on the 18 x 18 grid), so there are none;
  // the diagonal between the triangles does, and the fill rule gives each such sample to one of
  // them (the same object). The samples of a 2 x 2 grid are the reference's k = 2 rays.
  for (int samples : {1, 4}) {
    CAPTURE(samples);
    const Scene s = two_squares(samples);
    const int side = s.sample_side();
    Recorder off;
    const RunResult run = run_pipeline(s, make_plan(s), off);
    const Rendered ren = rendered_from(s, run, side);
    REQUIRE(ren.width == 9);
    REQUIRE(ren.height == 9);
    const ReferenceImage ref = ray_cast(s, side);
    CHECK(ren.coverage == ref.coverage);
    // Object from sample (s/2, s/2): the pixel centre for s = 1, (i + 3/4, j + 3/4) for s = 2.
    const RayCaster rc(s);
    const double at = (side / 2 + 0.5) / side;
    int same = 0;
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i)
        same += ren.object[size_t(j) * 9 + i] == rc.nearest(rc.pixel_ray(i + at, j + at)).object;
    CHECK(same == 81);
    // The fragments at the centre pixel's sample, in draw order: the near square's (object 0),
    // then the far square's (object 1, face 0). For s = 2 the sample (4.75, 4.75) is at view-plane
    // (0.056, -0.056), below the diagonal: the near square's triangle 1. (For s = 1 it is on the
    // diagonal, and the fill rule picks one.)
    const size_t c = 4 * 9 + 4;
    REQUIRE(ren.fragment_offsets.size() == 82);
    REQUIRE(ren.fragment_offsets[c + 1] - ren.fragment_offsets[c] == 2);
    const auto& near_fragment = ren.fragments[ren.fragment_offsets[c]];
    CHECK(near_fragment[0] == 0);
    if (side == 2) CHECK(near_fragment[1] == 1);
    CHECK(ren.fragments[ren.fragment_offsets[c] + 1] == std::array<int32_t, 2>{1, 0});
    CHECK(ren.fragment_offsets[1] == 0);  // pixel (0, 0): none
    const AccuracyError e = compare(ref, ren, s);
    CHECK(e.rmse_mean < 1e-7);
    CHECK(e.coverage_wrong == 0);
    CHECK(e.depth_order_wrong == 0);
    // The far square shows only at the centre, behind the near one: never.
    CHECK(ren.object[4 * 9 + 4] == 0);
  }
  const Scene s = two_squares(4);
  Recorder off;
  const RunResult run = run_pipeline(s, make_plan(s), off);
  CHECK_THROWS_AS(rendered_from(s, run, 4), std::invalid_argument);  // 18 is not 4 samples a side
}

TEST_CASE(
    "accuracy reference: the teapot's reference agrees with a fine tessellation drawn by the pipeline") {
  // A second method for the Bezier hits on real data: the pipeline's z-buffer of the teapot cut
  // into 24 x 24 quads per patch against the reference's depth at the same pixel centres, away
  // from silhouettes and seams. The facets' chords of about 0.1 on curvature radii of 1 or more
  // stray from the surface by about 0.1^2 / 8 = 0.001; along a slanting ray a few times that.
  Scene s = looking_down_z(48, 36, 0.5);
  s.camera.eye = {0, 3, -6}, s.camera.target = {0.1, 1.3, 0};
  Object pot;
  pot.name = "teapot";
  pot.surface = Surface{};
  pot.surface->kind = Surface::Bezier, pot.surface->name = "teapot",
  pot.surface->patches = teapot_patches();
  pot.surface->tessellation = 24;
  tessellate(pot);
  s.objects.push_back(pot);
  Recorder off;
  const RunResult run = run_pipeline(s, make_plan(s), off);
  const ReferenceImage ref = ray_cast(s, 1);
  const Rendered ren = rendered_from(s, run, 1);
  int compared = 0, hits = 0, coverage_off_silhouette = 0;
  double worst = 0;
  auto ze = [](double zs) { return 100.0 / (100.0 - zs * 99.0); };  // E14 undone, D = 1, F = 100
  for (int j = 1; j + 1 < 36; ++j)
    for (int i = 1; i + 1 < 48; ++i) {
      const size_t p = size_t(j) * 48 + i;
      hits += ref.object[p] >= 0;
      // all 8 neighbours on the same patch in both; some neighbour missed
      bool interior = true, silhouette = false;
      for (int b = -1; b <= 1; ++b)
        for (int a = -1; a <= 1; ++a) {
          const size_t q = size_t(j + b) * 48 + i + a;
          interior = interior && ref.object[q] >= 0 && ren.part[q] == ref.part[p] &&
                     ref.part[q] == ref.part[p];
          silhouette = silhouette || ref.object[q] != ref.object[p];
        }
      coverage_off_silhouette += ren.object[p] != ref.object[p] && !silhouette;
      if (!interior) continue;
      ++compared;
      worst = std::max(worst, std::abs(ze(ref.depth[p]) - ze(run.frame.depth[p])));
    }
  CHECK(hits > 300);  // the teapot covers about a quarter of the view
  CHECK(compared > 100);
  CHECK(worst < 0.01);
  // inside and outside differ only next to the true silhouette
  CHECK(coverage_off_silhouette == 0);
  const AccuracyError e = compare(ref, ren, s);
  CHECK(e.depth_order_wrong == 0);  // float depths, surfaces far apart: the z-buffer never errs
}
