// The accuracy reference (see reference.h): rays through the pixels against the true surfaces.
#include "accuracy/reference.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "base/newell.h"
#include "pipeline/reflection.h"
#include "scene/bezier.h"
#include "scene/transforms.h"

namespace pt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// each Bezier patch is cut into 8 x 8 sub-patches for the box hierarchy
constexpr int kSubdivide = 8;
// and a sub-patch into quarters, 4 times over, where Newton does not settle it
constexpr int kRefine = 4;
constexpr double kWiden = 0.01;   // a Newton hit may lie this fraction of a sub-patch outside it
constexpr double kDomain = 1e-9;  // and this far outside the patch's [0, 1] x [0, 1]
constexpr double kEdge = 1e-12;   // a polygon's edges belong to it, to this barycentric slack

// A ray in an object's model space: the same t as in the world, since M_world is affine.
struct ModelRay {
  dvec3 o, d;
  double tmin;
  dvec3 n1{0.0}, n2{0.0};  // two unit vectors across the ray: the plane in which it is a point
};

struct Box {
  dvec3 lo{kInf}, hi{-kInf};
  void add(const dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  void add(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
  dvec3 centre() const { return (lo + hi) * 0.5; }
  // The slab test: where the ray enters the box within [t0, t1], or infinity if it does not.
  double enter(const ModelRay& r, double t0, double t1) const {
    for (int a = 0; a < 3; ++a) {
      if (r.d[a] == 0) {
        if (r.o[a] < lo[a] || r.o[a] > hi[a]) return kInf;
        continue;
      }
      double ta = (lo[a] - r.o[a]) / r.d[a], tb = (hi[a] - r.o[a]) / r.d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      if (t0 > t1) return kInf;
    }
    return t0;
  }
};

// A bounding-box hierarchy over an object's primitives (polygons or sub-patches).
struct Bvh {
  struct Node {
    Box box;
    // leaf: order[first .. first+count); inner (count 0): children index+1 and first
    uint32_t first = 0, count = 0;
  };
  std::vector<Node> nodes;
  std::vector<uint32_t> order;

  void build(const std::vector<Box>& boxes) {
    order.resize(boxes.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    if (!boxes.empty()) node(boxes, 0, uint32_t(boxes.size()));
  }

  // Calls test(primitive, bound) for every primitive whose box the ray enters before `bound`;
  // test lowers bound when it finds a nearer hit. Nearer children are visited first.
  template <class Test>
  void visit(const ModelRay& r, double& bound, Test&& test) const {
    if (nodes.empty()) return;
    uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top) {
      const Node& n = nodes[stack[--top]];
      if (n.box.enter(r, r.tmin, bound) == kInf) continue;
      if (n.count) {
        for (uint32_t k = n.first; k < n.first + n.count; ++k) test(order[k], bound);
        continue;
      }
      const uint32_t a = uint32_t(&n - nodes.data()) + 1, b = n.first;
      const bool a_first =
          nodes[a].box.enter(r, r.tmin, bound) <= nodes[b].box.enter(r, r.tmin, bound);
      stack[top++] = a_first ? b : a;
      stack[top++] = a_first ? a : b;
    }
  }

 private:
  uint32_t node(const std::vector<Box>& boxes, uint32_t begin, uint32_t end) {
    const uint32_t index = uint32_t(nodes.size());
    nodes.push_back({});
    Box box, centres;
    for (uint32_t k = begin; k < end; ++k)
      box.add(boxes[order[k]]), centres.add(boxes[order[k]].centre());
    nodes[index].box = box;
    const dvec3 extent = centres.hi - centres.lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    // Depth stays below the traversal stack's 64: halving 2^32 primitives takes 32 levels.
    if (end - begin <= 4 || !(extent[axis] > 0)) {
      nodes[index].first = begin, nodes[index].count = end - begin;
      return index;
    }
    const uint32_t mid = (begin + end) / 2;
    std::nth_element(
        order.begin() + begin, order.begin() + mid, order.begin() + end,
        [&](uint32_t p, uint32_t q) { return boxes[p].centre()[axis] < boxes[q].centre()[axis]; });
    node(boxes, begin, mid);
    const uint32_t right = node(boxes, mid, end);
    nodes[index].first = right;
    return index;
  }
};

// Solves [a b c] x = r by Cramer's rule; false when the matrix is singular.
bool solve3(const dvec3& a, const dvec3& b, const dvec3& c, const dvec3& r, dvec3& x) {
  const double det = glm::dot(a, glm::cross(b, c));
  if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
  x = dvec3(glm::dot(r, glm::cross(b, c)), glm::dot(a, glm::cross(r, c)),
            glm::dot(a, glm::cross(b, r))) /
      det;
  return true;
}

// The part of a cubic Bezier curve (control points c[0..3]) over [a, b], by de Casteljau.
std::array<dvec3, 4> sub_curve(const std::array<dvec3, 4>& c, double a, double b) {
  auto split = [](const std::array<dvec3, 4>& p, double t, std::array<dvec3, 4>& left,
                  std::array<dvec3, 4>& right) {
    const dvec3 p01 = glm::mix(p[0], p[1], t), p12 = glm::mix(p[1], p[2], t),
                p23 = glm::mix(p[2], p[3], t);
    const dvec3 q0 = glm::mix(p01, p12, t), q1 = glm::mix(p12, p23, t), r = glm::mix(q0, q1, t);
    left = {p[0], p01, q0, r}, right = {r, q1, p23, p[3]};
  };
  std::array<dvec3, 4> left, right, unused;
  split(c, b, left, unused);  // [0, b]
  if (a <= 0) return left;
  split(left, a / b, unused, right);  // [a, b] of it
  return right;
}

// The control points of the sub-patch [u0, u1] x [v0, v1]: their convex hull holds it.
Patch sub_patch(const Patch& P, double u0, double u1, double v0, double v1) {
  Patch q;
  for (int j = 0; j < 4; ++j) {  // along u (index i) for each j
    const auto c = sub_curve({P[j], P[4 + j], P[8 + j], P[12 + j]}, u0, u1);
    for (int i = 0; i < 4; ++i) q[4 * i + j] = c[i];
  }
  for (int i = 0; i < 4; ++i) {  // then along v
    const auto c = sub_curve({q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]}, v0, v1);
    for (int j = 0; j < 4; ++j) q[4 * i + j] = c[j];
  }
  return q;
}

// A piece [u0, u1] x [v0, v1] of a patch, with its own control points (corners: Q[0] at (u0, v0),
// Q[12] at (u1, v0), Q[3] at (u0, v1), Q[15] at (u1, v1)).
struct SubPatch {
  uint32_t patch;
  double u0, u1, v0, v1;
  Patch Q;
};

// Splits a sub-patch into its four quarters, by de Casteljau at 1/2 along u, then along v.
std::array<SubPatch, 4> quarters(const SubPatch& s) {
  // The cubic c[0], c[step], c[2 step], c[3 step] split at 1/2 into h0 and h1, each written every
  // `out`.
  auto halves = [](const dvec3* c, int step, dvec3* h0, dvec3* h1, int out) {
    const dvec3 p01 = (c[0] + c[step]) * 0.5, p12 = (c[step] + c[2 * step]) * 0.5,
                p23 = (c[2 * step] + c[3 * step]) * 0.5;
    const dvec3 q0 = (p01 + p12) * 0.5, q1 = (p12 + p23) * 0.5, m = (q0 + q1) * 0.5;
    h0[0] = c[0], h0[out] = p01, h0[2 * out] = q0, h0[3 * out] = m;
    h1[0] = m, h1[out] = q1, h1[2 * out] = p23, h1[3 * out] = c[3 * step];
  };
  Patch lo, hi;  // u in the first and second half
  for (int j = 0; j < 4; ++j) halves(&s.Q[j], 4, &lo[j], &hi[j], 4);
  const double um = (s.u0 + s.u1) / 2, vm = (s.v0 + s.v1) / 2;
  std::array<SubPatch, 4> q;
  for (int h = 0; h < 2; ++h) {
    const Patch& P = h ? hi : lo;
    SubPatch& a = q[2 * h];
    SubPatch& b = q[2 * h + 1];
    a = {s.patch, h ? um : s.u0, h ? s.u1 : um, s.v0, vm, {}};
    b = {s.patch, a.u0, a.u1, vm, s.v1, {}};
    for (int i = 0; i < 4; ++i) halves(&P[4 * i], 1, &a.Q[4 * i], &b.Q[4 * i], 1);
  }
  return q;
}

// What one object's test found, in its model space.
struct LocalHit {
  double t = kInf;
  int32_t part = -1;
  dvec3 p{0.0}, n{0.0};  // n: the front side, not unit
  dvec2 uv{0.0};
};

// An object's polygon corners in model space, its centroid and Newell normal turned to the front.
struct Face {
  std::vector<dvec3> corners;
  dvec3 centroid{0.0}, front{0.0};  // front: unit, zero for a polygon without area
};
Face face_of(const Object& obj, uint32_t f) {
  Face face;
  for (uint32_t k = obj.face_offsets[f]; k < obj.face_offsets[f + 1]; ++k)
    face.corners.push_back(obj.vertices[obj.corners[k]]);
  for (const dvec3& c : face.corners) face.centroid += c / double(face.corners.size());
  // E9: clockwise front faces have Newell's normal pointing out of the front; ccw turns it round.
  face.front = unit_or_zero(front_normal(face.corners, obj.front_ccw));
  return face;
}

// Which side of the true surface is the front: the side the tessellation's front faces are on
// (a vote of its faces), so that culling and the normal agree with the polygons the pipeline
// draws. +1 when there are no faces to ask: the outside of a sphere, cross(du, dv) of a patch.
constexpr uint32_t kVoters = 32;  // about this many faces of each sphere or patch, spread over it

double sphere_side(const Object& obj) {
  double vote = 0;
  const uint32_t stride = std::max(1u, uint32_t(obj.face_count() / kVoters));
  for (uint32_t f = 0; f < obj.face_count(); f += stride) {
    const Face face = face_of(obj, f);
    vote += glm::dot(face.front, face.centroid);
  }
  return vote < 0 ? -1.0 : 1.0;
}

std::vector<double> patch_sides(const Object& obj) {
  const Surface& s = *obj.surface;
  std::vector<double> vote(s.patches.size(), 0.0);
  if (s.face_patch.size() == obj.face_count()) {
    constexpr int G = 9;  // a face asks the nearest of a 9 x 9 grid of the patch's normals
    std::vector<uint32_t> faces(s.patches.size(), 0), seen(s.patches.size(), 0);
    for (uint32_t p : s.face_patch)
      if (p < s.patches.size()) ++faces[p];
    std::vector<std::vector<std::pair<dvec3, dvec3>>> grid(s.patches.size());
    for (uint32_t f = 0; f < obj.face_count(); ++f) {
      const uint32_t p = s.face_patch[f];
      if (p >= s.patches.size() || seen[p]++ % std::max(1u, faces[p] / kVoters)) continue;
      if (grid[p].empty())
        for (int a = 0; a < G; ++a)
          for (int b = 0; b < G; ++b) {
            const PatchPoint pp = eval_patch(s.patches[p], a / double(G - 1), b / double(G - 1));
            grid[p].push_back({pp.p, unit_or_zero(glm::cross(pp.du, pp.dv))});
          }
      const Face face = face_of(obj, f);
      double nearest = kInf;
      dvec3 n(0.0);
      for (const auto& [q, qn] : grid[p])
        if (glm::length(qn) > 0 && glm::distance(q, face.centroid) < nearest)
          nearest = glm::distance(q, face.centroid), n = qn;
      vote[p] += glm::dot(face.front, n);
    }
  }
  std::vector<double> side;
  for (double v : vote) side.push_back(v < 0 ? -1.0 : 1.0);
  return side;
}

// One object, ready for rays.
struct Shape {
  enum Kind { Empty, Sphere, Bezier, Polygons } kind = Empty;
  const Object* obj = nullptr;
  dmat4 to_world{1.0}, to_model{1.0};
  dmat3 normals{1.0};  // E7: (M3^-1)^T
  double scale = 1;    // the model-space size, for tolerances
  double side = 1;     // sphere
  std::vector<double> patch_side;
  std::vector<SubPatch> subs;
  std::vector<Face> faces;
  Bvh bvh;

  void prepare(const Object& o, const dmat4& world) {
    obj = &o, to_world = world;
    const double det = glm::determinant(dmat3(world));
    // flattened to nothing: no surface to hit
    if (!(std::abs(det) > 0) || !std::isfinite(det)) return;
    to_model = glm::inverse(world), normals = normal_matrix(world);
    std::vector<Box> boxes;
    if (o.surface && o.surface->kind == Surface::Sphere) {
      kind = Sphere, side = sphere_side(o), scale = o.surface->radius;
      return;
    }
    if (o.surface && o.surface->kind == Surface::Bezier) {
      kind = Bezier, patch_side = patch_sides(o);
      for (uint32_t p = 0; p < o.surface->patches.size(); ++p)
        for (int a = 0; a < kSubdivide; ++a)
          for (int b = 0; b < kSubdivide; ++b) {
            const double u0 = a / double(kSubdivide), u1 = (a + 1) / double(kSubdivide);
            const double v0 = b / double(kSubdivide), v1 = (b + 1) / double(kSubdivide);
            const Patch q = sub_patch(o.surface->patches[p], u0, u1, v0, v1);
            Box box;
            for (const dvec3& c : q) box.add(c);
            boxes.push_back(box);
            subs.push_back({p, u0, u1, v0, v1, q});
          }
    } else {
      kind = Polygons;
      for (uint32_t f = 0; f < o.face_count(); ++f) {
        faces.push_back(face_of(o, f));
        Box box;
        for (const dvec3& c : faces.back().corners) box.add(c);
        boxes.push_back(box);
      }
    }
    Box all;
    for (const Box& b : boxes) all.add(b);
    scale = boxes.empty() ? 1.0 : std::max(glm::length(all.hi - all.lo), 1e-300);
    // Rounding in the sub-patch control points must not cut a hit off: pad each box a little.
    for (Box& b : boxes) b.lo -= 1e-9 * scale, b.hi += 1e-9 * scale;
    bvh.build(boxes);
  }

  // Is a hit at t, part `part` nearer than the best so far (ties: the lower part)?
  static bool better(double t, int32_t part, double bound, const LocalHit& best) {
    return t < bound || (t == bound && (best.part < 0 || part < best.part));
  }

  // The nearest hit before `bound` (of part `only`, unless -1); lowers bound when found.
  bool intersect(const ModelRay& r, int32_t only, double& bound, LocalHit& best) const {
    const double before = bound;
    const int32_t before_part = best.part;
    switch (kind) {
      case Empty: return false;
      case Sphere:
        if (only <= 0) sphere(r, bound, best);
        break;
      case Bezier:
        bvh.visit(r, bound, [&](uint32_t s, double& b) {
          if (only < 0 || subs[s].patch == uint32_t(only)) patch(r, subs[s], b, best);
        });
        break;
      case Polygons:
        bvh.visit(r, bound, [&](uint32_t f, double& b) {
          if (only < 0 || f == uint32_t(only)) polygon(r, f, b, best);
        });
        break;
    }
    return bound != before || best.part != before_part;
  }

  bool culled(const dvec3& front, const dvec3& d) const {
    // E9 in model space: N.(E - P) > 0 is -t N.d > 0, and N.d is the same in every space
    // (the normal moves with M^-T, the direction with M).
    return obj->cull && !(glm::dot(front, d) < 0);
  }

  void sphere(const ModelRay& r, double& bound, LocalHit& best) const {
    const double R = obj->surface->radius;
    const double a = glm::dot(r.d, r.d), b = glm::dot(r.o, r.d), c = glm::dot(r.o, r.o) - R * R;
    const double disc = b * b - a * c;
    if (!(disc >= 0) || a == 0) return;
    // |o + t d|^2 = R^2, the stable pair of roots
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    double t1 = q / a, t2 = c / q;
    if (t1 > t2) std::swap(t1, t2);
    for (double t : {t1, t2}) {
      if (!(t >= r.tmin) || !better(t, 0, bound, best)) continue;
      const dvec3 p = r.o + t * r.d, n = unit_or_zero(p) * side;
      if (culled(n, r.d)) continue;
      best = {t, 0, p, n, dvec2(0.0)};
      bound = t;
      return;
    }
  }

  void polygon(const ModelRay& r, uint32_t f, double& bound, LocalHit& best) const {
    const Face& face = faces[f];
    const double nd = glm::dot(face.front, r.d);
    if (nd == 0 || !std::isfinite(nd) || culled(face.front, r.d)) return;
    const std::vector<dvec3>& c = face.corners;
    const double t = glm::dot(face.front, c[0] - r.o) / nd;  // ray meets the polygon's plane
    if (!(t >= r.tmin) || !better(t, int32_t(f), bound, best)) return;
    const dvec3 p = r.o + t * r.d;
    // Inside the convex polygon iff inside a triangle of its fan from corner 0; that triangle's
    // barycentric coordinates carry the texture coordinates (affine in 3D: exact on the polygon).
    for (size_t k = 1; k + 1 < c.size(); ++k) {
      const dvec3 e1 = c[k] - c[0], e2 = c[k + 1] - c[0];
      const double area = glm::dot(face.front, glm::cross(e1, e2));
      if (area == 0) continue;
      const double beta = glm::dot(face.front, glm::cross(p - c[0], e2)) / area;
      const double gamma = glm::dot(face.front, glm::cross(e1, p - c[0])) / area;
      if (beta < -kEdge || gamma < -kEdge || beta + gamma > 1 + kEdge) continue;
      dvec2 uv(0.0);
      if (!obj->uv.empty()) {
        const uint32_t o = obj->face_offsets[f];
        const dvec2 &a = obj->uv[obj->corners[o]], &b = obj->uv[obj->corners[o + k]],
                    &d = obj->uv[obj->corners[o + k + 1]];
        uv = a + beta * (b - a) + gamma * (d - a);
      }
      best = {t, int32_t(f), p, face.front, uv};
      bound = t;
      return;
    }
  }

  // Newton's method on S(u, v) = o + t d for (u, v, t), from (u, v, t), kept within a width of
  // sub-patch s (a ray that wanders off meets the surface elsewhere, or not at all). True when
  // it converged.
  bool newton(const Patch& P, const SubPatch& s, const ModelRay& r, double& u, double& v,
              double& t) const {
    const double du = s.u1 - s.u0, dv = s.v1 - s.v0;
    for (int it = 0; it < 16; ++it) {
      const PatchPoint pp = eval_patch(P, u, v);
      dvec3 step;
      if (!solve3(pp.du, pp.dv, -r.d, r.o + t * r.d - pp.p, step)) return false;
      u += step.x, v += step.y, t += step.z;
      if (!std::isfinite(u + v + t) || u < s.u0 - du || u > s.u1 + du || v < s.v0 - dv ||
          v > s.v1 + dv)
        return false;
      if (std::abs(step.x) + std::abs(step.y) < 1e-13 &&
          std::abs(step.z) <= 1e-13 * std::max(1.0, std::abs(t)))
        break;
    }
    const PatchPoint pp = eval_patch(P, u, v);
    return glm::length(pp.p - (r.o + t * r.d)) <= 1e-9 * scale;
  }

  // Can the ray meet sub-patch s before `bound`? Not if its control points, which hold it in
  // their convex hull, all lie on one side of a plane containing the ray (seen along the ray,
  // the ray is a point outside the octagon around them), or all beyond bound or before tmin.
  static bool may_hit(const ModelRay& r, const SubPatch& s, double bound) {
    double lo[5], hi[5];
    std::fill(lo, lo + 5, kInf), std::fill(hi, hi + 5, -kInf);
    const double dd = glm::dot(r.d, r.d);
    for (const dvec3& c : s.Q) {
      const dvec3 q = c - r.o;
      const double x = glm::dot(q, r.n1), y = glm::dot(q, r.n2);
      const double v[5] = {x, y, x + y, x - y, glm::dot(q, r.d) / dd};
      for (int k = 0; k < 5; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    }
    for (int k = 0; k < 4; ++k)
      if (lo[k] > 0 || hi[k] < 0) return false;
    // A point of the ray in the hull is a convex combination of the control points, and so is
    // its t of theirs.
    return lo[4] <= bound && hi[4] >= r.tmin;
  }

  // Sub-patch s, and where Newton cannot settle it (a ray grazing a fold meets it twice, or
  // the first guess is poor), its quarters, down to 1/16 of a box-hierarchy leaf each way.
  void patch(const ModelRay& r, const SubPatch& s, double& bound, LocalHit& best,
             int depth = 0) const {
    if (!may_hit(r, s, bound)) return;
    const Patch& P = obj->surface->patches[s.patch];
    // First guess: where the ray meets the parallelogram through the sub-patch's corners (a
    // small sub-patch is nearly flat).
    const dvec3 &c00 = s.Q[0], &c10 = s.Q[12], &c01 = s.Q[3], &c11 = s.Q[15];
    const dvec3 m = (c00 + c10 + c01 + c11) * 0.25;
    const dvec3 eu = ((c10 - c00) + (c11 - c01)) * 0.5, ev = ((c01 - c00) + (c11 - c10)) * 0.5;
    dvec3 g(0.0, 0.0, glm::dot(m - r.o, r.d) / glm::dot(r.d, r.d));
    if (solve3(eu, ev, -r.d, r.o - m, g))
      g.x = std::clamp(g.x, -0.5, 0.5), g.y = std::clamp(g.y, -0.5, 0.5);
    const double du = s.u1 - s.u0, dv = s.v1 - s.v0;
    double u = (s.u0 + s.u1) / 2 + g.x * du, v = (s.v0 + s.v1) / 2 + g.y * dv, t = g.z;
    if (newton(P, s, r, u, v, t) && t >= r.tmin) {
      const bool inside = u >= s.u0 - kWiden * du && u <= s.u1 + kWiden * du &&
                          v >= s.v0 - kWiden * dv && v <= s.v1 + kWiden * dv;
      const bool on_patch = u >= -kDomain && u <= 1 + kDomain && v >= -kDomain && v <= 1 + kDomain;
      const dvec3 n = patch_normal(P, u, v) * patch_side[s.patch];
      const bool front = glm::dot(n, r.d) < 0;
      if (inside && on_patch && !culled(n, r.d) && better(t, int32_t(s.patch), bound, best))
        best = {t, int32_t(s.patch), r.o + t * r.d, n, dvec2(u, v)}, bound = t;
      // A front face is where the ray enters the surface: nothing of this piece lies nearer.
      // When it is in a neighbouring piece, that piece's own test takes it.
      if (front) return;
      // A back face (or none found): a nearer front face may hide in a fold; look in the quarters.
    }
    if (depth == kRefine) return;
    for (const SubPatch& q : quarters(s)) patch(r, q, bound, best, depth + 1);
  }

  // cross(du, dv); where it vanishes (a patch edge collapsed to a point, like the teapot lid's
  // top), its direction just inside the patch, the limit the tessellation's normals approach.
  dvec3 patch_normal(const Patch& P, double u, double v) const {
    for (double towards = 0; towards < 1; towards = towards == 0 ? 1e-7 : towards * 10) {
      const double uu = std::clamp(u + (0.5 - u) * towards, 0.0, 1.0),
                   vv = std::clamp(v + (0.5 - v) * towards, 0.0, 1.0);
      const PatchPoint pp = eval_patch(P, uu, vv);
      const dvec3 n = unit_or_zero(glm::cross(pp.du, pp.dv));
      if (glm::length(n) > 0) return n;
    }
    return dvec3(0.0);
  }
};

}  // namespace

struct RayCaster::Impl {
  const Scene& scene;
  ViewFrame view;
  std::vector<Shape> shapes;

  explicit Impl(const Scene& s) : scene(s), view(view_matrix(s.camera)) {
    const std::vector<dmat4> world = world_matrices(s);  // E5, as the world stage composes them
    shapes.resize(s.objects.size());
    for (size_t o = 0; o < s.objects.size(); ++o) shapes[o].prepare(s.objects[o], world[o]);
  }

  Hit find(const Ray& ray, int32_t object, int32_t part) const {
    double bound = ray.tmax;
    LocalHit best;
    int32_t winner = -1;
    for (size_t o = 0; o < shapes.size(); ++o) {
      if (object >= 0 && int32_t(o) != object) continue;
      const Shape& s = shapes[o];
      if (s.kind == Shape::Empty) continue;
      ModelRay r{dvec3(s.to_model * dvec4(ray.origin, 1.0)), dmat3(s.to_model) * ray.direction,
                 ray.tmin};
      const dvec3 d = unit_or_zero(r.d), a = std::abs(d.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
      r.n1 = unit_or_zero(glm::cross(d, a)), r.n2 = glm::cross(d, r.n1);
      // An object drawn later wins a tie of equal t only if nothing was hit yet (E19 keeps the
      // first).
      LocalHit mine = winner < 0 ? best : LocalHit{};
      double b = bound;
      if (s.intersect(r, part, b, mine) && (winner < 0 || b < bound))
        best = mine, bound = b, winner = int32_t(o);
    }
    Hit h;
    if (winner < 0) return h;
    const Shape& s = shapes[winner];
    h.object = winner, h.part = best.part, h.t = best.t, h.uv = best.uv;
    h.point = dvec3(s.to_world * dvec4(best.p, 1.0));
    h.normal = unit_or_zero(s.normals * best.n);  // E7
    return h;
  }
};

RayCaster::RayCaster(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
RayCaster::~RayCaster() = default;

Ray RayCaster::pixel_ray(double x, double y) const {
  const Scene& s = impl_->scene;
  const Camera& cam = s.camera;
  const double W = s.image_width(), H = s.image_height(), a = W / H;
  const double xs = 2 * x / W - 1, ys = 1 - 2 * y / H;  // E15 undone
  const ViewFrame& v = impl_->view;
  // E10 and E14 undone at ze = D: xe = xs a h, ye = ys h.
  return {cam.eye, xs * a * cam.h * v.U + ys * cam.h * v.V + cam.D * v.N, 1.0, cam.F / cam.D};
}

Hit RayCaster::nearest(const Ray& ray) const { return impl_->find(ray, -1, -1); }

Hit RayCaster::on_part(const Ray& ray, int32_t object, int32_t part) const {
  if (object < 0 || size_t(object) >= impl_->shapes.size() || part < 0) return Hit{};
  return impl_->find(ray, object, part);
}

dvec3 RayCaster::colour(const Hit& hit) const {
  const Scene& s = impl_->scene;
  if (!hit.hit()) return s.background;
  const Object& o = s.objects[hit.object];
  const dvec3 C = surface_colour(o.material, hit.uv);
  // as the shade stage: unlit objects show their colour as it is
  if (s.shading_of(o) == Shading::None) return C;
  return reflect(s, o.material, hit.point, hit.normal, s.camera.eye).I(C);  // E24
}

double RayCaster::depth(const Hit& hit) const {
  if (!hit.hit()) return 1.0;
  const Camera& cam = impl_->scene.camera;
  const double ze = glm::dot(hit.point - cam.eye, impl_->view.N);  // E6's z
  return cam.F * (1 - cam.D / ze) / (cam.F - cam.D);               // E14
}

ojson ReferenceImage::to_json() const {
  size_t hit = 0;
  double covered = 0;
  for (size_t p = 0; p < object.size(); ++p) hit += object[p] >= 0, covered += coverage[p];
  return {{"width", width},
          {"height", height},
          {"rays_per_pixel", k * k},
          {"grid", {k, k}},
          {"centre_hits", hit},
          {"mean_coverage", object.empty() ? 0.0 : covered / double(object.size())}};
}

ReferenceImage ray_cast(const Scene& scene, int k, int threads) {
  if (k < 1 || k > 64)
    throw std::invalid_argument("ray_cast: k must be 1 to 64 rays per pixel side, not " +
                                std::to_string(k));
  const RayCaster caster(scene);
  ReferenceImage img;
  img.width = scene.image_width(), img.height = scene.image_height(), img.k = k;
  const size_t n = size_t(img.width) * img.height;
  img.rgb.assign(3 * n, 0.f), img.coverage.assign(n, 0.f), img.object.assign(n, -1),
      img.part.assign(n, -1);
  img.depth.assign(n, 1.f), img.t.assign(n, kInf), img.point.assign(n, dvec3(0.0)),
      img.normal.assign(n, dvec3(0.0));
  auto row = [&](int j) {
    for (int i = 0; i < img.width; ++i) {
      const size_t p = size_t(j) * img.width + i;
      dvec3 sum(0.0);
      int hits = 0;
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
          const Hit h = caster.nearest(caster.pixel_ray(i + (a + 0.5) / k, j + (b + 0.5) / k));
          sum += glm::clamp(caster.colour(h), 0.0, 1.0);  // what a PNG of that ray would show
          hits += h.hit();
        }
      sum /= double(k * k);
      img.rgb[3 * p] = float(sum.r), img.rgb[3 * p + 1] = float(sum.g),
                  img.rgb[3 * p + 2] = float(sum.b);
      img.coverage[p] = float(hits / double(k * k));
      const Hit c = caster.nearest(caster.pixel_ray(i + 0.5, j + 0.5));
      if (!c.hit()) continue;
      img.object[p] = c.object, img.part[p] = c.part, img.depth[p] = float(caster.depth(c));
      img.t[p] = c.t, img.point[p] = c.point, img.normal[p] = c.normal;
    }
  };
  const int T = std::clamp(threads, 1, std::max(1, img.height));
  std::vector<std::thread> pool;
  for (int id = 1; id < T; ++id)
    pool.emplace_back([&, id] {
      for (int j = id; j < img.height; j += T) row(j);
    });
  for (int j = 0; j < img.height; j += T) row(j);
  for (std::thread& t : pool) t.join();
  return img;
}

}  // namespace pt
