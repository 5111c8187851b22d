#include "scene/surfaces.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "scene/bezier.h"
#include "scene/sphere.h"

namespace pt {
namespace {

using Curve = std::array<dvec3, 4>;

struct Less {
  bool operator()(const dvec3& a, const dvec3& b) const {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  }
};

// The point k/n along a patch's boundary curve. Two patches that share the curve (the same
// control points, in either direction) compute it by the same expression in the same order,
// so they get the same bits and the weld below joins them exactly.
dvec3 boundary_point(Curve c, int k, int n) {
  if (c[0] == c[1] && c[1] == c[2] && c[2] == c[3]) return c[0];  // a collapsed edge is one point
  const Curve r = {c[3], c[2], c[1], c[0]};
  if (std::lexicographical_compare(r.begin(), r.end(), c.begin(), c.end(), Less()))
    c = r, k = n - k;
  const double t = double(k) / n, s = double(n - k) / n;
  return (s * s * s) * c[0] + (3 * t * s * s) * c[1] + (3 * t * t * s) * c[2] + (t * t * t) * c[3];
}

bool on_boundary(int i, int j, int n) { return i == 0 || i == n || j == 0 || j == n; }

// S(i/n, j/n); on the patch's boundary, by its boundary curve alone.
dvec3 grid_point(const Patch& P, int i, int j, int n) {
  if (i == 0) return boundary_point({P[0], P[1], P[2], P[3]}, j, n);
  if (i == n) return boundary_point({P[12], P[13], P[14], P[15]}, j, n);
  if (j == 0) return boundary_point({P[0], P[4], P[8], P[12]}, i, n);
  if (j == n) return boundary_point({P[3], P[7], P[11], P[15]}, i, n);
  return eval_patch(P, double(i) / n, double(j) / n).p;
}

// How far apart the control points lie: the scale that "zero" is judged against.
double extent(const Patch& P) {
  double e = 0;
  for (const dvec3& q : P)
    for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(q[c] - P[0][c]));
  return e;
}

// The patch's unit normal cross(dS/du, dS/dv) at (u, v). Where an edge collapses to a point
// (dS/dv = 0 all along u = 0, as at the teapot's lid knob) the cross product is 0; the normal
// there is its limit from inside the patch, taken a hair (1e-6 in u or v) inside.
dvec3 patch_normal(const Patch& P, double u, double v, double scale) {
  const PatchPoint q = eval_patch(P, u, v);
  const double tiny = 1e-9 * scale, lu = glm::length(q.du), lv = glm::length(q.dv);
  const dvec3 n = glm::cross(q.du, q.dv);
  if (lu > tiny && lv > tiny && glm::length(n) > 1e-9 * lu * lv) return glm::normalize(n);
  const bool fold = lu > tiny && lv > tiny;  // du and dv parallel: step both ways
  const double d = 1e-6;
  const double u2 = lv <= tiny || fold ? u + (u < 0.5 ? d : -d) : u;
  const double v2 = lu <= tiny || fold ? v + (v < 0.5 ? d : -d) : v;
  const PatchPoint r = eval_patch(P, u2, v2);
  const dvec3 m = glm::cross(r.du, r.dv);
  return glm::length(m) > 0 ? glm::normalize(m) : dvec3(0.0);
}

// Triangles being collected: welded vertices, the exact normals summed at each.
struct Mesh {
  std::vector<dvec3> positions, normal_sum;
  std::vector<uint32_t> corners, face_patch;
  std::map<dvec3, uint32_t, Less> welded;  // boundary points only: interior ones are never shared

  uint32_t vertex(const dvec3& p, bool weld) {
    if (weld) {
      auto [it, fresh] = welded.try_emplace(p, uint32_t(positions.size()));
      if (!fresh) return it->second;
    }
    positions.push_back(p);
    normal_sum.push_back(dvec3(0.0));
    return uint32_t(positions.size() - 1);
  }

  // A triangle of zero area (two corners welded into one, as along a collapsed patch edge, or
  // all three on a line) draws nothing and would only trouble the polygon checks: left out.
  void triangle(uint32_t a, uint32_t b, uint32_t c, uint32_t patch) {
    if (a == b || b == c || a == c) return;
    const dvec3 &A = positions[a], &B = positions[b], &C = positions[c];
    const double longest = std::max({glm::length(B - A), glm::length(C - B), glm::length(A - C)});
    if (!(glm::length(glm::cross(B - A, C - A)) > 1e-14 * longest * longest)) return;
    corners.insert(corners.end(), {a, b, c});
    face_patch.push_back(patch);
  }
};

// Each patch as an n x n grid of quads, each split into the triangles (a, b, c) and (a, c, d)
// with a = S(u, v), b = S(u + 1/n, v), c = S(u + 1/n, v + 1/n), d = S(u, v + 1/n): both have
// cross(b - a, c - a) along cross(dS/du, dS/dv), the patch's outward normal.
Mesh tessellate_patches(const Surface& s) {
  const int n = s.tessellation;
  Mesh m;
  const size_t points = size_t(n + 1) * (n + 1);
  m.positions.reserve(points * s.patches.size()), m.normal_sum.reserve(points * s.patches.size());
  m.corners.reserve(6 * size_t(n) * n * s.patches.size()),
      m.face_patch.reserve(2 * size_t(n) * n * s.patches.size());
  std::vector<uint32_t> grid(points);
  for (size_t p = 0; p < s.patches.size(); ++p) {
    const Patch& P = s.patches[p];
    const double scale = extent(P);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const uint32_t id = m.vertex(grid_point(P, i, j, n), on_boundary(i, j, n));
        if (s.exact_normals)
          m.normal_sum[id] += patch_normal(P, double(i) / n, double(j) / n, scale);
        grid[size_t(i) * (n + 1) + j] = id;
      }
    auto at = [&](int i, int j) { return grid[size_t(i) * (n + 1) + j]; };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        m.triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1), uint32_t(p));
        m.triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1), uint32_t(p));
      }
  }
  return m;
}

Mesh tessellate_sphere(const Surface& s) {
  TriMesh t = icosphere(s.radius, s.tessellation);
  Mesh m;
  m.positions = std::move(t.vertices);
  m.normal_sum = std::move(t.normals);
  m.corners = std::move(t.corners);
  return m;
}

}  // namespace

long long surface_triangles(const Surface& s, long long level) {
  return s.kind == Surface::Sphere ? 20 * level * level
                                   : 2 * level * level * (long long)s.patches.size();
}

std::string tessellation_problem(const Surface& s, long long level) {
  const long long most = s.kind == Surface::Sphere ? kMaxSphereTessellation : kMaxPatchTessellation;
  if (level < 1 || level > most)
    return "the tessellation " + std::to_string(level) +
           " is out of range: expected a whole number from 1 to " + std::to_string(most) +
           (s.kind == Surface::Sphere
                ? " (the icosphere's frequency: 20 f^2 triangles)"
                : " (quads along each side of a patch: 2 f^2 triangles each)");
  const long long triangles = surface_triangles(s, level);
  if (triangles <= kMaxSurfaceTriangles) return "";
  long long fit = 0;
  while (fit < most && surface_triangles(s, fit + 1) <= kMaxSurfaceTriangles) ++fit;
  const std::string what = s.kind == Surface::Sphere
                               ? "the sphere"
                               : "its " + std::to_string(s.patches.size()) + " patches";
  return "at tessellation " + std::to_string(level) + " " + what + " would make " +
         std::to_string(triangles) + " triangles, more than the limit of " +
         std::to_string(kMaxSurfaceTriangles) + " for one object; " +
         (fit ? "use a tessellation of at most " + std::to_string(fit)
              : "split the patches over several objects");
}

void tessellate(Object& obj) {
  Surface& s = *obj.surface;
  Mesh m = s.kind == Surface::Sphere ? tessellate_sphere(s) : tessellate_patches(s);
  // Only the vertices some triangle uses (a patch of no area leaves some unused), in order.
  std::vector<uint32_t> renumber(m.positions.size(), UINT32_MAX);
  obj.vertices.clear(), obj.normals.clear(), obj.uv.clear();
  for (uint32_t& c : m.corners) {
    if (renumber[c] == UINT32_MAX) {
      renumber[c] = uint32_t(obj.vertices.size());
      obj.vertices.push_back(m.positions[c]);
      if (s.exact_normals)
        obj.normals.push_back(glm::length(m.normal_sum[c]) > 0 ? glm::normalize(m.normal_sum[c])
                                                               : dvec3(0.0));
    }
    c = renumber[c];
  }
  // Counter-clockwise front faces (E9) read every triangle the other way round: reversed here,
  // the outside stays the outside.
  if (obj.front_ccw)
    for (size_t t = 0; t < m.corners.size(); t += 3) std::swap(m.corners[t + 1], m.corners[t + 2]);
  obj.corners = std::move(m.corners);
  obj.face_offsets.clear();
  for (size_t f = 0; f <= obj.corners.size() / 3; ++f) obj.face_offsets.push_back(uint32_t(3 * f));
  s.face_patch = std::move(m.face_patch);
}

void set_tessellation(Scene& scene, int level) {
  bool any = false;
  for (const Object& obj : scene.objects)
    if (obj.surface) {
      any = true;
      if (std::string problem = tessellation_problem(*obj.surface, level); !problem.empty())
        throw InputError("--tessellation " + std::to_string(level) + ": " + scene.file + ": " +
                         obj.path + ".surface: " + problem);
    }
  if (!any)
    throw InputError(
        "--tessellation: " + scene.file +
        " has no curved surface to tessellate (an object with \"surface\"); leave the option out");
  for (Object& obj : scene.objects)
    if (obj.surface) {
      obj.surface->tessellation = level;
      tessellate(obj);
      scene.override_knob("", obj.path + ".surface.tessellation", std::to_string(level));
    }
}

ojson surfaces_json(const Scene& scene) {
  ojson list = ojson::array();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    if (!obj.surface) continue;
    const Surface& s = *obj.surface;
    const bool sphere = s.kind == Surface::Sphere;
    ojson rec = {{"object", o},
                 {"kind", s.name},
                 {"tessellation", s.tessellation},
                 {"triangles", obj.face_count()}};
    if (sphere)
      rec["radius"] = s.radius;
    else
      rec["patches"] = s.patches.size();
    rec["normals"] = !s.exact_normals ? "averaged: E23"
                     : sphere         ? "exact: the sphere's own, position / radius"
                                      : "exact: cross(dS/du, dS/dv) of the patch";
    list.push_back(rec);
  }
  return list;
}

}  // namespace pt
