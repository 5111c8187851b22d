// Curved surfaces as polygons: Bezier patches, the Utah teapot and spheres tessellated by
// scene/surfaces.cpp, the scene format's "surface" key, and the --tessellation knob.
//
// Expected values are worked out by hand from the patch formula (scene/bezier.h), from the
// teapot's published data, from Euler's formula, or by a second method (a ray cast through the
// tessellation), never copied from the program's output.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli_helpers.h"
#include "frame/image_io.h"
#include "pipeline/stages.h"
#include "plan/plan.h"
#include "scene/bezier.h"
#include "scene/load.h"
#include "scene/surfaces.h"
#include "scene/teapot.h"

using namespace pt;

namespace {

const std::string kTeapotScene = std::string(PIPETRACE_SOURCE_DIR) + "/tests/scenes/teapot.json";

Scene scene_of(const std::string& objects, const std::string& extra = "") {
  const std::string text = R"({ "pipetrace": 1, "image": { "width": 32, "height": 24 },
    "camera": { "eye": [0, 0, -10], "target": [0, 0, 0], "up": [0, 1, 0], "D": 1, "F": 100, "h": 1 },)" +
                           extra + R"( "objects": [)" + objects + "] }";
  return parse_scene(text, "surface.json", ".");
}

std::string error_of(const std::string& objects, const std::string& extra = "") {
  try {
    scene_of(objects, extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

Object surface_object(const Surface& s) {
  Object o;
  o.surface = s;
  tessellate(o);
  return o;
}

Surface teapot(int level, bool exact = false) {
  Surface s;
  s.kind = Surface::Bezier;
  s.name = "teapot";
  s.patches = teapot_patches();
  s.tessellation = level;
  s.exact_normals = exact;
  return s;
}

dvec3 corner(const Object& o, size_t f, int k) {
  return o.vertices[o.corners[o.face_offsets[f] + k]];
}
dvec3 face_normal(const Object& o, size_t f) {
  return glm::normalize(
      glm::cross(corner(o, f, 1) - corner(o, f, 0), corner(o, f, 2) - corner(o, f, 0)));
}
dvec3 centroid(const Object& o, size_t f) {
  return (corner(o, f, 0) + corner(o, f, 1) + corner(o, f, 2)) / 3.0;
}

// The vertex of `o` nearest to p, and how far it is.
size_t nearest_vertex(const Object& o, const dvec3& p, double* distance = nullptr) {
  size_t best = 0;
  for (size_t v = 1; v < o.vertices.size(); ++v)
    if (glm::length(o.vertices[v] - p) < glm::length(o.vertices[best] - p)) best = v;
  if (distance) *distance = glm::length(o.vertices[best] - p);
  return best;
}

double degrees_between(const dvec3& a, const dvec3& b) {  // by atan2: acos loses small angles
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180 / 3.14159265358979323846;
}

}  // namespace

TEST_CASE(
    "bezier: a patch whose control points lie on a plane tessellates onto that plane, with its normal") {
  // P_ij = O + a_i A + b_j B with a and b increasing: S(u, v) = O + a(u) A + b(v) B, so dS/du is
  // along A, dS/dv along B, and cross(A, B) = (1,0,2) x (0,1,3) = (-2, -3, 1) is the normal
  // (the plane z = 2x + 3y through O = (1, 1, 5)).
  const dvec3 O(1, 1, 5), A(1, 0, 2), B(0, 1, 3), n = glm::normalize(dvec3(-2, -3, 1));
  const double a[4] = {0, 0.2, 0.7, 1}, b[4] = {0, 0.4, 0.5, 1};
  Surface s;
  s.kind = Surface::Bezier;
  s.name = "bezier";
  s.patches.resize(1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) s.patches[0][4 * i + j] = O + a[i] * A + b[j] * B;
  s.tessellation = 5;
  s.exact_normals = true;
  const Object o = surface_object(s);
  CHECK(o.face_count() == 2 * 5 * 5);
  CHECK(o.vertices.size() == 6 * 6);
  CHECK(s.patches[0][0] == O);
  for (const dvec3& p : o.vertices) CHECK(std::abs(p.z - (2 * p.x + 3 * p.y)) < 1e-12);
  for (const dvec3& N : o.normals) CHECK(glm::length(N - n) < 1e-12);
  // front faces (E9) along n
  for (size_t f = 0; f < o.face_count(); ++f) CHECK(glm::length(face_normal(o, f) - n) < 1e-9);
  double d;
  nearest_vertex(o, O + A + B, &d);  // S(1, 1) = P_33
  CHECK(d == 0);
}

TEST_CASE("bezier: a bilinear patch written as a bicubic one, at (0.5, 0.5)") {
  // Control points on the bilinear patch through the corners C00, C10 (u = 1), C01 (v = 1),
  // C11 at (i/3, j/3): degree elevation, so S(u, v) is that bilinear patch. At (0.5, 0.5):
  // the corners' mean (2, 1, 1); dS/du = (C10 - C00)/2 + (C11 - C01)/2 = (4, 0, 2);
  // dS/dv = (C01 - C00)/2 + (C11 - C10)/2 = (0, 2, 1).
  const dvec3 C00(0, 0, 0), C10(4, 0, 1), C01(0, 2, 0), C11(4, 2, 3);
  Patch P;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double u = i / 3.0, v = j / 3.0;
      P[4 * i + j] = (1 - u) * (1 - v) * C00 + u * (1 - v) * C10 + (1 - u) * v * C01 + u * v * C11;
    }
  const PatchPoint q = eval_patch(P, 0.5, 0.5);
  CHECK(glm::length(q.p - dvec3(2, 1, 1)) < 1e-14);
  CHECK(glm::length(q.du - dvec3(4, 0, 2)) < 1e-13);
  CHECK(glm::length(q.dv - dvec3(0, 2, 1)) < 1e-13);
  Surface s;
  s.kind = Surface::Bezier;
  s.patches = {P};
  s.tessellation = 2;  // the grid point (1, 1) is S(0.5, 0.5)
  double d;
  nearest_vertex(surface_object(s), dvec3(2, 1, 1), &d);
  CHECK(d < 1e-14);
}

TEST_CASE("teapot: 32 patches of Newell's data, y up, its bounding box and symmetries") {
  const std::vector<Patch> t = teapot_patches();
  REQUIRE(t.size() == 32);
  // The data's extremes (z up): x from -3.0 (the handle) to 3.525 (the spout's lip), y from -2
  // to 2 (the body's widest), z from 0 (the bottom) to 3.15 (the lid's knob). y up: (x, z, -y).
  dvec3 lo(1e9), hi(-1e9);
  for (const Patch& p : t)
    for (const dvec3& q : p) lo = glm::min(lo, q), hi = glm::max(hi, q);
  CHECK(lo == dvec3(-3.0, 0.0, -2.0));
  CHECK(hi == dvec3(3.525, 3.15, 2.0));
  // Rim, body (two rings), lid (two rings) and bottom: each group of 4 is one patch turned by a
  // quarter about the y axis, (x, z) -> (-z, x) or back, control point by control point.
  auto turned = [](const Patch& a, const Patch& b, int sense) {
    for (int k = 0; k < 16; ++k) {
      const dvec3 r = sense > 0 ? dvec3(-a[k].z, a[k].y, a[k].x) : dvec3(a[k].z, a[k].y, -a[k].x);
      if (r != b[k]) return false;
    }
    return true;
  };
  for (int g : {0, 4, 8, 20, 24, 28}) {
    const int sense = turned(t[g], t[g + 1], 1) ? 1 : -1;
    for (int k = 0; k < 4; ++k)
      CHECK_MESSAGE(turned(t[g + k], t[g + (k + 1) % 4], sense), "patch " << g + k + 1);
  }
  // Handle and spout: each pair is mirrored in z = 0 (the data's y = 0), the v order reversed.
  for (int g : {12, 14, 16, 18})
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const dvec3 m = t[g][4 * (3 - j) + i];
        CHECK_MESSAGE(t[g + 1][4 * j + i] == dvec3(m.x, m.y, -m.z), "patch " << g + 2);
      }
  // The first point of the data, (1.4, 0.0, 2.4), is the first corner of the rim.
  CHECK(t[0][0] == dvec3(1.4, 2.4, 0.0));
}

TEST_CASE("teapot: triangle counts, 64 n^2 - 8 n, and vertices by Euler's formula") {
  // 32 patches x 2 n^2 triangles; the lid's knob (patches 21-24) and the bottom (29-32) each
  // have one edge whose four control points are one point, where n triangles have no area.
  for (int n : {2, 3, 4, 8}) {
    const Object o = surface_object(teapot(n));
    CHECK(o.face_count() == size_t(64 * n * n - 8 * n));
    REQUIRE(o.surface->face_patch.size() == o.face_count());
    std::vector<int> per(32);
    for (uint32_t p : o.surface->face_patch) ++per[p];
    for (int p = 0; p < 32; ++p)
      CHECK_MESSAGE(per[p] == ((p >= 20 && p < 24) || p >= 28 ? 2 * n * n - n : 2 * n * n),
                    "patch " << p + 1);
    // The pieces: rim + body + bottom (a disc: chi 1), the lid (a disc: 1), the handle and the
    // spout (open tubes: 0), the handle's lower end touching the body at one point (data point
    // 69, (-2, 0.9, 0)), which joins two pieces at a vertex: chi = 1 + 1 + 0 + 0 - 1 = 1. With
    // 16 n boundary edges (below), E = (3 F + 16 n) / 2 and V = chi + E - F.
    const long long F = 64LL * n * n - 8 * n, E = (3 * F + 16 * n) / 2;
    CHECK(o.vertices.size() == size_t(1 + E - F));
    // Nothing the loader's polygon check would refuse (no repeated corner).
    int refused = 0;
    for (size_t f = 0; f < o.face_count(); ++f)
      refused += !polygon_problem({corner(o, f, 0), corner(o, f, 1), corner(o, f, 2)}).empty();
    CHECK(refused == 0);
  }
  // At n = 1 the spout's lip (patches 19, 20) is one quad each, whose corners (data points
  // 174, 177, 194, 197 and 174, 177, 194, 197 mirrored) all lie on the line y = 2.4, z = 0:
  // no area either, so 56 - 4 = 52.
  const Object one = surface_object(teapot(1));
  CHECK(one.face_count() == 52);
}

TEST_CASE(
    "teapot: welded, every inner edge shared by two triangles in opposite directions, open only at its known rims") {
  for (int n : {2, 5}) {
    const Object o = surface_object(teapot(n));
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t f = 0; f < o.face_count(); ++f)
      for (int k = 0; k < 3; ++k)
        ++directed[{o.corners[3 * f + k], o.corners[3 * f + (k + 1) % 3]}];
    bool once = true;
    std::vector<std::pair<uint32_t, uint32_t>> boundary;
    for (const auto& [e, count] : directed) {
      once = once && count == 1;  // no edge twice the same way: consistently wound
      if (!directed.count({e.second, e.first})) boundary.push_back(e);
    }
    CHECK(once);
    // The open curves, worked out from the data (y up): the rim's inner lip (y = 2.4, r 1.4),
    // the lid's edge (y = 2.4, r 1.3), the spout's mouth (y = 2.4, x 2.7 to 3.3) and its root
    // (x = 1.7), the handle's top end (x -1.6 to -1.5, y 2.025 to 2.25) and its lower end
    // (x -2 to -1.9, y 0.6 to 0.9): 4 n + 4 n + 2 n + 2 n + 2 n + 2 n edges.
    auto r = [](const dvec3& p) { return std::hypot(p.x, p.z); };
    auto in = [](double v, double a, double b) { return v >= a - 1e-12 && v <= b + 1e-12; };
    const std::vector<std::pair<std::string, std::function<bool(const dvec3&)>>> curves = {
        {"rim lip",
         [&](const dvec3& p) { return std::abs(p.y - 2.4) < 1e-12 && in(r(p), 1.35, 1.45); }},
        {"lid edge",
         [&](const dvec3& p) { return std::abs(p.y - 2.4) < 1e-12 && in(r(p), 1.25, 1.35); }},
        {"spout mouth",
         [&](const dvec3& p) { return std::abs(p.y - 2.4) < 1e-12 && in(p.x, 2.7, 3.3); }},
        {"spout root", [&](const dvec3& p) { return std::abs(p.x - 1.7) < 1e-12; }},
        {"handle top", [&](const dvec3& p) { return in(p.x, -1.6, -1.5) && in(p.y, 2.025, 2.25); }},
        {"handle foot", [&](const dvec3& p) { return in(p.x, -2.0, -1.9) && in(p.y, 0.6, 0.9); }}};
    std::map<std::string, int> on;
    for (const auto& [a, b] : boundary) {
      std::string which = "(none)";
      for (const auto& [name, test] : curves)
        if (test(o.vertices[a]) && test(o.vertices[b])) which = name;
      ++on[which];
    }
    CHECK(boundary.size() == size_t(16 * n));
    CHECK(on["(none)"] == 0);
    CHECK(on["rim lip"] == 4 * n);
    CHECK(on["lid edge"] == 4 * n);
    CHECK(on["spout mouth"] == 2 * n);
    CHECK(on["spout root"] == 2 * n);
    CHECK(on["handle top"] == 2 * n);
    CHECK(on["handle foot"] == 2 * n);
  }
}

TEST_CASE("teapot: every triangle is a front face from outside") {
  const Object o = surface_object(teapot(6));
  const std::vector<Patch> t = teapot_patches();
  // Body and bottom: the whole outside faces away from (0, 1, 0), a point inside the pot
  // (the body's wall bulges out to r = 2, the bottom lies below it).
  int body = 0, outward = 0;
  for (size_t f = 0; f < o.face_count(); ++f) {
    const uint32_t p = o.surface->face_patch[f];
    if ((p >= 4 && p < 12) || p >= 28) {
      ++body;
      outward += glm::dot(face_normal(o, f), centroid(o, f) - dvec3(0, 1, 0)) > 0;
    }
    // away from the y axis
    if (p >= 4 && p < 12)
      CHECK(glm::dot(face_normal(o, f), dvec3(centroid(o, f).x, 0, centroid(o, f).z)) > 0);
  }
  CHECK(body == 12 * 72 - 4 * 6);
  CHECK(outward == body);
  // Every patch at its middle S(0.5, 0.5) (a vertex at level 6), by the triangles of the patch
  // around that vertex, against the outside worked out from the data: the rim's roll, the
  // lid's dome and the spout's lip face up there; the body and the knob away from the y axis;
  // the bottom down; the handle's and spout's tubes away from their plane of symmetry z = 0.
  for (int p = 0; p < 32; ++p) {
    const dvec3 mid = eval_patch(t[p], 0.5, 0.5).p;
    double d;
    const size_t v = nearest_vertex(o, mid, &d);
    REQUIRE(d < 1e-12);
    dvec3 sum(0.0);
    int around = 0;
    for (size_t f = 0; f < o.face_count(); ++f)
      if (o.surface->face_patch[f] == uint32_t(p) &&
          (o.corners[3 * f] == v || o.corners[3 * f + 1] == v || o.corners[3 * f + 2] == v))
        sum += face_normal(o, f), ++around;
    CHECK(around == 6);  // an inner grid vertex: 6 triangles with the (a, c) diagonals
    const dvec3 N = glm::normalize(sum), radial(mid.x, 0, mid.z);
    bool ok;
    if (p < 4 || (p >= 24 && p < 28) || (p >= 18 && p < 20))
      ok = N.y > 0.5;
    else if (p < 12 || (p >= 20 && p < 24))
      ok = glm::dot(N, radial) > 0;
    else if (p >= 28)
      ok = N.y < -0.5;
    else
      ok = N.z * mid.z > 0;  // handle 13-16, spout 17-18
    CHECK_MESSAGE(ok, "patch " << p + 1 << ": normal " << N.x << " " << N.y << " " << N.z);
  }
}

TEST_CASE("teapot: exact normals at the lid's knob, the bottom's centre and a seam") {
  const Object o = surface_object(teapot(4, true));
  REQUIRE(o.normals.size() == o.vertices.size());
  double d;
  // The knob's top (0, 3.15, 0) and the bottom's centre (0, 0, 0), where an edge of 4 patches
  // collapses to a point: the surface of revolution's normal there is along its axis.
  size_t top = nearest_vertex(o, dvec3(0, 3.15, 0), &d);
  CHECK(d == 0);
  CHECK(glm::length(o.normals[top] - dvec3(0, 1, 0)) < 1e-6);
  size_t bottom = nearest_vertex(o, dvec3(0, 0, 0), &d);
  CHECK(d == 0);
  CHECK(glm::length(o.normals[bottom] - dvec3(0, -1, 0)) < 1e-6);
  // (2, 0.9, 0): the corner of 4 body patches where the wall is vertical (control points at
  // r = 2 above and below), so the normal is radial, (1, 0, 0), from every patch.
  size_t seam = nearest_vertex(o, dvec3(2, 0.9, 0), &d);
  CHECK(d == 0);
  CHECK(glm::length(o.normals[seam] - dvec3(1, 0, 0)) < 1e-12);
  for (const dvec3& N : o.normals) CHECK(std::abs(glm::length(N) - 1) < 1e-12);
}

TEST_CASE(
    "sphere: 20 f^2 triangles, exact normals are position / radius, E23's averages close to them") {
  Scene s = scene_of(
      R"({ "surface": { "kind": "sphere", "radius": 2.5, "tessellation": 16, "normals": "exact" } },
                        { "surface": { "kind": "sphere", "radius": 2.5, "tessellation": 16 } },
                        { "surface": { "kind": "sphere", "radius": 2.5, "tessellation": 32 } })",
      R"( "shading": "gouraud", "lights": [{ "type": "ambient" }],)");
  const Object& exact = s.objects[0];
  CHECK(exact.face_count() == 20 * 16 * 16);
  CHECK(exact.vertices.size() == 10 * 16 * 16 + 2);
  for (size_t v = 0; v < exact.vertices.size(); ++v)
    CHECK(glm::length(exact.normals[v] - exact.vertices[v] / 2.5) < 1e-12);
  CHECK(s.objects[1].normals.empty());  // left to E23
  const Plan plan = make_plan(s);
  const WorldOut w = world_stage(s, plan, nullptr);
  auto worst = [&](size_t o) {
    double most = 0;
    for (size_t v = 0; v < s.objects[o].vertices.size(); ++v)
      most = std::max(most, degrees_between(w.vertex_normals[w.topology.first_vertex[o] + v],
                                            s.objects[o].vertices[v]));
    return most;
  };
  CHECK(worst(0) < 1e-9);  // the exact normals, carried by the (identity) normal matrix
  // Each face's normal points at the centre of the cap its 3 corners cut from the sphere, so
  // it is within that cap's angular radius of each corner's exact normal, and so is E23's
  // average: the bound is the largest cap.
  double cap = 0;
  const Object& avg = s.objects[1];
  for (size_t f = 0; f < avg.face_count(); ++f)
    cap = std::max(cap, degrees_between(face_normal(avg, f), corner(avg, f, 0)));
  const double e16 = worst(1), e32 = worst(2);
  CHECK(e16 > 0);
  CHECK(e16 <= cap);
  CHECK(e32 < e16);  // finer, closer
  MESSAGE("E23 against exact: " << e16 << " degrees at f = 16 (caps up to " << cap << "), " << e32
                                << " at f = 32");
}

TEST_CASE(
    "surface in the scene format: defaults written down, a counter-clockwise object reversed") {
  Scene s = scene_of(
      R"({ "surface": { "kind": "teapot" } }, { "surface": { "kind": "sphere" }, "front_face": "ccw" })");
  CHECK(s.defaults_applied["objects[0].surface.tessellation"] == 4);
  CHECK(s.defaults_applied["objects[0].surface.normals"] == "averaged");
  CHECK(s.defaults_applied["objects[1].surface.radius"] == 1.0);
  CHECK(s.defaults_applied["objects[1].surface.tessellation"] == 8);
  CHECK(s.objects[0].face_count() == 64 * 16 - 32);
  const Object& ccw = s.objects[1];
  CHECK(ccw.face_count() == 20 * 64);
  // Front faces run counter-clockwise: cross(b - a, c - a) points into the sphere.
  for (size_t f = 0; f < ccw.face_count(); ++f)
    CHECK(glm::dot(face_normal(ccw, f), centroid(ccw, f)) < 0);
}

TEST_CASE("surface in the scene format: every mistake named with its path") {
  auto has = [](const std::string& message, std::initializer_list<const char*> parts) {
    bool all = true;
    for (const char* p : parts) all = all && message.find(p) != std::string::npos;
    if (!all) MESSAGE(message);
    return all;
  };
  CHECK(has(error_of(R"({ "surface": { "kind": "cube" } })"),
            {"surface.json: objects[0].surface.kind:", "\"sphere\", \"teapot\", \"bezier\"",
             "\"cube\""}));
  CHECK(has(error_of(R"({ "surface": { "radius": 1 } })"),
            {"objects[0].surface:", "missing \"kind\""}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "radius": 0 } })"),
            {"objects[0].surface.radius:", "> 0"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "radius": -2 } })"),
            {"objects[0].surface.radius:", "> 0"}));
  std::string fifteen = "[";
  for (int k = 0; k < 15; ++k)
    fifteen += std::string(k ? "," : "") + "[0, 0, " + std::to_string(k) + "]";
  fifteen += "]";
  CHECK(has(error_of(R"({ "surface": { "kind": "bezier", "patches": [)" + fifteen + "] } }"),
            {"objects[0].surface.patches[0]:", "exactly 16", "found 15"}));
  std::string sixteen = fifteen.substr(0, fifteen.size() - 1) + ", [1, \"NaN\", 2]]";
  CHECK(has(error_of(R"({ "surface": { "kind": "bezier", "patches": [)" + sixteen + "] } }"),
            {"objects[0].surface.patches[0][15][1]:", "expected a number"}));
  std::string huge = fifteen.substr(0, fifteen.size() - 1) + ", [1, 1e999, 2]]";
  CHECK(has(error_of(R"({ "surface": { "kind": "bezier", "patches": [)" + huge + "] } }"),
            {"objects[0].surface.patches[0][15][1]:", "too large"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "bezier" } })"),
            {"objects[0].surface:", "needs \"patches\""}));
  CHECK(has(error_of(R"({ "surface": { "kind": "bezier", "patches": [] } })"),
            {"objects[0].surface.patches:", "at least one patch"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "tessellation": 0 } })"),
            {"objects[0].surface.tessellation:", "out of range", "1 to 1024"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "tessellation": 1025 } })"),
            {"objects[0].surface.tessellation:", "1 to 1024"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "teapot", "tessellation": 257 } })"),
            {"objects[0].surface.tessellation:", "1 to 256"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "tessellation": 2.5 } })"),
            {"objects[0].surface.tessellation:", "whole number"}));
  // The cap: 4 000 000 triangles. A sphere: 20 * 448^2 = 4 014 080 is over, 20 * 447^2 =
  // 3 996 180 fits. The teapot: 64 * 251^2 = 4 032 064 is over, 64 * 250^2 = 4 000 000 fits.
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "tessellation": 448 } })"),
            {"objects[0].surface.tessellation:", "4014080 triangles", "limit of 4000000",
             "at most 447"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "teapot", "tessellation": 251 } })"),
            {"objects[0].surface.tessellation:", "4032064 triangles", "limit of 4000000",
             "at most 250"}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "normals": "smooth" } })"),
            {"objects[0].surface.normals:", "\"averaged\"", "\"exact\""}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere", "patches": [] } })"),
            {"objects[0].surface:", "unknown key \"patches\""}));
  CHECK(has(error_of(R"({ "surfce": { "kind": "sphere" } })"),
            {"objects[0]:", "did you mean \"surface\""}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere" }, "vertices": [[0, 0, 0]] })"),
            {"objects[0]:", "either \"surface\" or \"vertices\""}));
  CHECK(has(error_of(R"({ "surface": { "kind": "sphere" }, "mesh": "cube.obj" })"),
            {"objects[0]:", "either \"surface\" or \"mesh\""}));
  CHECK(has(
      error_of(
          R"({ "surface": { "kind": "teapot" }, "material": { "texture": { "checker": {} } } })"),
      {"objects[0].material:", "no texture coordinates", "remove \"texture\""}));
  CHECK(has(
      error_of(
          R"({ "vertices": [[0, 0, 5], [0, 1, 5], [1, 0, 5]], "faces": [[0, 1, 2]], "uv": [[0, 0], [0, 1], [1, 0]],
                          "material": { "texture": { "checker": {} } },
                          "children": [{ "surface": { "kind": "sphere" } }] })"),
      {"objects[0].children[0]:", "no texture coordinates", "parent's texture"}));
}

TEST_CASE("set_tessellation: every surface again at the new level, recorded as an override") {
  Scene s = scene_of(
      R"({ "surface": { "kind": "teapot", "tessellation": 2 } }, { "surface": { "kind": "sphere", "tessellation": 3 } })");
  CHECK(s.objects[0].face_count() == 64 * 4 - 16);
  set_tessellation(s, 5);
  CHECK(s.objects[0].face_count() == 64 * 25 - 40);
  CHECK(s.objects[1].face_count() == 20 * 25);
  CHECK(s.objects[0].surface->tessellation == 5);
  CHECK(s.overrides["objects[0].surface.tessellation"] == "5");
  CHECK(s.overrides["objects[1].surface.tessellation"] == "5");
  // A level that does not suit one surface changes none; a scene without surfaces is refused.
  CHECK_THROWS_WITH_AS(
      set_tessellation(s, 300),
      doctest::Contains("objects[0].surface: the tessellation 300 is out of range"), InputError);
  CHECK(s.objects[1].face_count() == 20 * 25);
  Scene plain =
      scene_of(R"({ "vertices": [[0, 0, 5], [0, 1, 5], [1, 0, 5]], "faces": [[0, 1, 2]] })");
  CHECK_THROWS_WITH_AS(set_tessellation(plain, 4), doctest::Contains("no curved surface"),
                       InputError);
  // A default the knob replaces leaves defaults_applied.
  Scene d = scene_of(R"({ "surface": { "kind": "sphere" } })");
  REQUIRE(d.defaults_applied.contains("objects[0].surface.tessellation"));
  set_tessellation(d, 2);
  CHECK_FALSE(d.defaults_applied.contains("objects[0].surface.tessellation"));
}

TEST_CASE(
    "teapot end to end: each pixel's depth is the nearest outside face a ray through it meets") {
  Scratch s("teapot");
  Run r = pipetrace("render " + quote(kTeapotScene) + " -o " + quote(s / "out"), s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  int w = 0, h = 0;
  std::vector<float> depth;
  REQUIRE(read_rgb_image(s / "out/depth.exr", 1 << 20, w, h, depth).empty());
  const Scene scene = load_scene(kTeapotScene);
  REQUIRE(w == scene.width);
  REQUIRE(h == scene.height);
  // A second method: the camera of E6 and E10 by hand, a ray through each pixel centre, hit
  // against every triangle (Moller-Trumbore). A face is a front face when the eye is on the
  // side cross(b - a, c - a) points to (E9). With outward triangles, the nearest hit of all is
  // nearly always a front face, and its distance along N is the pixel's ze.
  const Camera& c = scene.camera;
  const dvec3 N = glm::normalize(c.target - c.eye), U = glm::normalize(glm::cross(c.up, N)),
              V = glm::cross(N, U);
  const Object& o = scene.objects[0];
  const double aspect = double(w) / h;
  int rays = 0, covered = 0, agree = 0, front_nearest = 0, depth_ok = 0;
  for (int j = 1; j < h; j += 3)
    for (int i = 1; i < w; i += 3) {
      const double xs = 2 * (i + 0.5) / w - 1, ys = 1 - 2 * (j + 0.5) / h;
      // ze = 1 along it
      const dvec3 dir = N + (xs * aspect * c.h / c.D) * U + (ys * c.h / c.D) * V;
      double nearest = 1e300, nearest_front = 1e300;
      for (size_t f = 0; f < o.face_count(); ++f) {
        const dvec3 a = corner(o, f, 0), e1 = corner(o, f, 1) - a, e2 = corner(o, f, 2) - a;
        const dvec3 pv = glm::cross(dir, e2);
        const double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-14) continue;
        const dvec3 tv = c.eye - a;
        const double u = glm::dot(tv, pv) / det;
        const dvec3 qv = glm::cross(tv, e1);
        const double v = glm::dot(dir, qv) / det, t = glm::dot(e2, qv) / det;
        if (u < 0 || v < 0 || u + v > 1 || t <= 0) continue;
        nearest = std::min(nearest, t);
        if (glm::dot(glm::cross(e1, e2), c.eye - a) > 0) nearest_front = std::min(nearest_front, t);
      }
      ++rays;
      const float zs = depth[3 * (size_t(j) * w + i)];
      const bool drawn = zs < 1.0f, hit = nearest_front < 1e300;
      agree += drawn == hit;
      if (!hit) continue;
      ++covered;
      front_nearest += nearest_front == nearest;
      const double ze = c.D / (1 - zs * (c.F - c.D) / c.F);  // E14 solved for ze
      depth_ok += drawn && std::abs(ze - nearest_front) < 1e-3 * nearest_front;
    }
  MESSAGE(rays << " rays, " << covered << " on the teapot, " << agree << " agree on coverage, "
               << front_nearest << " nearest is a front face, " << depth_ok << " depths agree");
  CHECK(covered > rays / 8);                       // the teapot fills a good part of the picture
  CHECK(agree >= rays - rays / 50);                // coverage differs only on a few edge pixels
  CHECK(front_nearest >= covered - covered / 50);  // outward faces: the nearest hit is a front face
  CHECK(depth_ok >= covered - covered / 50);
}

TEST_CASE(
    "--tessellation: the trace records the override and the world stage where normals come from") {
  Scratch s("teapot-trace");
  Run r = pipetrace("trace " + quote(kTeapotScene) + " -o " + quote(s / "out") +
                        " --tessellation 3 --stages world --snapshot-every 0",
                    s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  const nlohmann::json t = read_json(s / "out/trace.json");
  CHECK(t["overrides"]["objects[0].surface.tessellation"] == "3");
  CHECK_FALSE(t["defaults_applied"].contains("objects[0].surface.tessellation"));
  const nlohmann::json world = read_json(s / "out/01-world.json");
  REQUIRE(world["surfaces"].size() == 1);
  const nlohmann::json& e = world["surfaces"][0];
  CHECK(e["object"] == 0);
  CHECK(e["kind"] == "teapot");
  CHECK(e["tessellation"] == 3);
  CHECK(e["triangles"] == 64 * 9 - 24);
  CHECK(e["patches"] == 32);
  CHECK(e["normals"] == "averaged: E23");
  Run bad = pipetrace(
      "render " + quote(std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json") +
          " -o " + quote(s / "x") + " --tessellation 3",
      s);
  CHECK(bad.code == 1);
  CHECK(bad.err.find("no curved surface") != std::string::npos);
}

TEST_CASE(
    "trace: without --snapshot-every a scene of more than 200 polygons keeps to about 200 z-buffer snapshots") {
  Scratch s("snapshot-default");
  // --tessellation 3: 64 * 9 - 24 = 552 triangles (above), so a snapshot every ceil(552 / 200) = 3.
  Run r = pipetrace("trace " + quote(kTeapotScene) + " -o " + quote(s / "out") +
                        " --tessellation 3 --stages depth --no-pictures",
                    s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  CHECK(read_json(s / "out/trace.json")["trace_filter"]["snapshot_every"] == 3);
  const nlohmann::json depth = read_json(s / "out/07-depth.json");
  size_t snapshots = 0, k = 0;
  for (const nlohmann::json& rec : depth["records"]) {
    ++k;
    if (!rec.contains("snapshot")) continue;
    ++snapshots;
    CHECK(k % 3 == 0);
  }
  CHECK(snapshots == (k - 1) / 3);  // never after the last polygon: that one is "final"
  Run all = pipetrace("trace " + quote(kTeapotScene) + " -o " + quote(s / "all") +
                          " --tessellation 3 --stages depth --no-pictures --snapshot-every 1",
                      s);
  REQUIRE_MESSAGE(all.code == 0, all.err);
  CHECK(read_json(s / "all/trace.json")["trace_filter"]["snapshot_every"] == 1);
  Run small = pipetrace(
      "trace " + quote(std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json") +
          " -o " + quote(s / "small") + " --stages depth --no-pictures",
      s);
  REQUIRE_MESSAGE(small.code == 0, small.err);
  // 8 polygons: every one
  CHECK(read_json(s / "small/trace.json")["trace_filter"]["snapshot_every"] == 1);
}
