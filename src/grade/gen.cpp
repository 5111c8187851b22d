#include "grade/gen.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/glm.hpp>

#include "scene/load.h"

namespace pt::grade {
namespace {

using glm::dvec3;

// std::mt19937_64 is the same everywhere; everything on top of it is written out here.
class Rng {
 public:
  explicit Rng(uint64_t seed) : e_(seed) {}
  double unit() { return double(e_() >> 11) * 0x1.0p-53; }  // [0, 1), 53 random bits
  int64_t integer(int64_t lo, int64_t hi) { return lo + int64_t(e_() % uint64_t(hi - lo + 1)); }
  bool chance(double p) { return unit() < p; }
  // A multiple of 1/64 in [lo, hi]: exact in binary and short in the file.
  double grid(double lo, double hi) {
    const int64_t a = int64_t(std::ceil(lo * 64)), b = int64_t(std::floor(hi * 64));
    return double(integer(a, std::max(a, b))) / 64.0;
  }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[size_t(integer(0, int64_t(v.size()) - 1))];
  }

 private:
  std::mt19937_64 e_;
};

ojson vec(const dvec3& v) { return ojson::array({v.x, v.y, v.z}); }

// E9 with the eye at the origin (world space is eye space here): Newell's normal against V = -P0.
double facing(const std::vector<dvec3>& p) {
  dvec3 n(0.0);
  for (size_t i = 1; i + 1 < p.size(); ++i) n += glm::cross(p[i] - p[0], p[i + 1] - p[0]);
  return glm::dot(n, -p[0]);
}

struct Gen {
  Rng rng;
  Difficulty diff;
  int W = 64, H = 48;
  double D = 1, F = 30, h = 0.5;
  ojson objects = ojson::array();
  int count = 0;

  double a() const { return double(W) / H; }
  // The view's half-width and half-height at depth ze (E10).
  double half_w(double ze) const { return a() * h * ze / D; }
  double half_h(double ze) const { return h * ze / D; }

  dvec3 in_view(double ze_lo, double ze_hi, double margin) {
    const double ze = rng.grid(ze_lo, ze_hi);
    return {rng.grid(-half_w(ze) * margin, half_w(ze) * margin),
            rng.grid(-half_h(ze) * margin, half_h(ze) * margin), ze};
  }

  ojson material() {
    ojson m = {{"color", {rng.grid(0.1, 0.95), rng.grid(0.1, 0.95), rng.grid(0.1, 0.95)}},
               {"ka", rng.grid(0.4, 1)},
               {"kd", rng.grid(0.3, 0.9)},
               {"ks", rng.chance(0.5) ? 0.0 : rng.grid(0.1, 0.6)},
               {"n", rng.pick(std::vector<double>{1, 5, 10, 20, 40})}};
    return m;
  }
  const char* shading() {
    if (diff == Difficulty::Easy) return "flat";
    return rng.pick(std::vector<const char*>{"flat", "flat", "gouraud", "phong", "none"});
  }

  // One object holding one polygon, wound to face the eye (or away from it).
  ojson& polygon(const std::string& kind, std::vector<dvec3> p, bool front = true) {
    if ((facing(p) > 0) != front) std::reverse(p.begin(), p.end());
    ojson verts = ojson::array(), face = ojson::array();
    for (size_t i = 0; i < p.size(); ++i) verts.push_back(vec(p[i])), face.push_back(i);
    objects.push_back({{"name", kind + "-" + std::to_string(count++)},
                       {"shading", shading()},
                       {"material", material()},
                       {"vertices", verts},
                       {"faces", ojson::array({face})}});
    return objects.back();
  }

  std::vector<dvec3> triangle(double ze_lo, double ze_hi, double margin) {
    return {in_view(ze_lo, ze_hi, margin), in_view(ze_lo, ze_hi, margin),
            in_view(ze_lo, ze_hi, margin)};
  }
  // A parallelogram: exactly planar, since every coordinate is on the 1/64 grid.
  std::vector<dvec3> quad(double ze_lo, double ze_hi, double margin) {
    const dvec3 p = in_view(ze_lo, ze_hi, margin);
    const double s = half_h(p.z) * margin;
    const dvec3 u(rng.grid(-s, s), rng.grid(-s, s), rng.grid(-1, 1)),
        v(rng.grid(-s, s), rng.grid(-s, s), rng.grid(-1, 1));
    return {p, p + u, p + u + v, p + v};
  }

  // A cube, its faces clockwise from outside (as lessons/01-pipeline's), scaled, turned, placed.
  ojson& box(const dvec3& at, double size, const char* shade) {
    ojson verts = ojson::array();
    for (const dvec3& v : {dvec3(-1, -1, -1), dvec3(1, -1, -1), dvec3(1, 1, -1), dvec3(-1, 1, -1),
                           dvec3(-1, -1, 1), dvec3(1, -1, 1), dvec3(1, 1, 1), dvec3(-1, 1, 1)})
      verts.push_back(vec(v));
    ojson faces = ojson::parse("[[0,3,2,1],[4,5,6,7],[0,4,7,3],[1,2,6,5],[3,7,6,2],[0,1,5,4]]");
    ojson transform = ojson::array({{{"scale", size}},
                                    {{"rotate_y", double(rng.integer(-80, 80))}},
                                    {{"rotate_x", double(rng.integer(-60, 60))}},
                                    {{"translate", vec(at)}}});
    objects.push_back({{"name", "box-" + std::to_string(count++)},
                       {"shading", shade},
                       {"material", material()},
                       {"transform", transform},
                       {"vertices", verts},
                       {"faces", faces}});
    return objects.back();
  }

  // ---- the pieces of each difficulty ----

  void easy_pieces() {
    const double far = std::min(F * 0.5, 10.0);
    for (int64_t k = rng.integer(2, 4); k > 0; --k) {
      if (rng.chance(0.5))
        polygon("triangle", triangle(D + 1, far, 0.8));
      else
        polygon("quad", quad(D + 2, far, 0.6));
    }
    const double ze = rng.grid(5, 8), s = rng.grid(0.5, 1);
    box({rng.grid(-half_w(ze) * 0.4, half_w(ze) * 0.4),
         rng.grid(-half_h(ze) * 0.4, half_h(ze) * 0.4), ze},
        s, shading());
  }

  void medium_pieces() {
    // across the side planes
    for (int64_t k = rng.integer(1, 2); k > 0; --k) polygon("wide", triangle(D + 1, 12, 1.8));
    // culled
    polygon("back", triangle(D + 1, 10, 0.8), false);
    ojson& both = polygon("two-sided", quad(D + 2, 9, 0.7), rng.chance(0.5));
    both["cull"] = false;
  }

  void hard_pieces() {
    // Behind the eye and across the near plane: the clipper must work before the divide.
    {
      const dvec3 behind(rng.grid(-1, 1), rng.grid(-1, 1), -rng.grid(0.5, 2));
      polygon("behind-eye", {behind, in_view(3, 6, 0.7), in_view(3, 6, 0.7)});
      polygon("near-plane", {dvec3(rng.grid(-0.3, 0.3), rng.grid(-0.3, 0.3), D * 0.5),
                             in_view(D + 1, 5, 0.6), in_view(D + 1, 5, 0.6)});
    }
    aligned_quads();
    // The same triangle twice: equal depths at every pixel, so E19's < (not <=) decides.
    {
      std::vector<dvec3> t = triangle(D + 2, 8, 0.6);
      polygon("duplicate-first", t);
      polygon("duplicate-second", t);
    }
    if (rng.chance(0.5))
      polygon("far-plane", {in_view(F * 0.7, F * 0.8, 0.5), in_view(F * 1.2, F * 1.3, 0.5),
                            in_view(F * 0.7, F * 1.3, 0.5)});
    if (rng.chance(0.5)) {
      const dvec3 p = in_view(D + 2, 8, 0.6), q = in_view(D + 2, 8, 0.6);
      polygon("sliver", {p, q, q + dvec3(1.0 / 64, -1.0 / 64, 0)});
    }
    if (rng.chance(0.5)) fan();
    if (rng.chance(0.4)) {
      const double ze = D + rng.grid(3, 6);
      polygon("huge",
              {dvec3(-70000, -30000, ze), dvec3(0, 60000, ze + 1), dvec3(70000, -30000, ze)});
    }
    if (rng.chance(0.3)) {
      const dvec3 p = in_view(D + 2, 8, 0.6), q = in_view(D + 2, 8, 0.6);
      polygon("zero-area", {p, q, q + (q - p)});
    }
    if (rng.chance(0.5))
      box({rng.grid(-0.3, 0.3), rng.grid(-0.3, 0.3), D + rng.grid(0.3, 0.8)}, rng.grid(0.6, 1),
          rng.chance(0.5) ? "gouraud" : "phong");
  }

  // What every medium and hard scene holds for the parts it grades, whatever the dice say
  // (drawn last, from a stream of their own: the pieces before them are as they were).
  void guaranteed_pieces() {
    if (diff == Difficulty::Medium)
      polygon("behind-eye", {dvec3(rng.grid(-1, 1), rng.grid(-1, 1), -rng.grid(0.5, 2)),
                             in_view(3, 6, 0.7), in_view(3, 6, 0.7)});
    on_plane();
    two_planes();
    curved_phong();
  }

  // A corner exactly on the top plane, b = w - y = 0 (E11): y = ye and w = (h / D) ze (E10)
  // are the same double, since ze is on the 1/64 grid and h / D is 3/8, 1/2 or 5/8. One corner
  // above the plane, one below: the clipper meets b0 = 0 (E13).
  void on_plane() {
    const double ze = rng.grid(D + 2, 8), s = h / D;
    const dvec3 on(rng.grid(-half_w(ze) * 0.5, half_w(ze) * 0.5), s * ze, ze);
    polygon("on-plane",
            {on, dvec3(rng.grid(-half_w(ze) * 0.5, half_w(ze) * 0.5), half_h(ze) * 1.5, ze),
             in_view(ze, ze + 1, 0.5)});
  }

  // A corner beyond the left and the top planes, the others inside: its edges leave through the
  // left plane above the top one (y at x = -w is 3/2 of the half-height), so each is cut by the
  // left plane and then by the top (E13, plane after plane).
  void two_planes() {
    const double ze = rng.grid(D + 2, 8), w = half_w(ze), hh = half_h(ze);
    const dvec3 far_corner(-2 * w, 3 * hh, ze);
    auto near_centre = [&] {
      return dvec3(rng.grid(-w * 0.2, w * 0.2), rng.grid(-hh * 0.2, hh * 0.2), ze);
    };
    polygon("two-planes", {far_corner, near_centre(), near_centre() + dvec3(0, -hh * 0.5, 0)});
  }

  // A coarse sphere (an icosahedron), Phong-shaded: between its corners the interpolated normals
  // are well short of unit length (E22), so a normal left unnormalised changes E24's terms.
  void curved_phong() {
    const double ze = rng.grid(5, 9), r = half_h(ze) * rng.grid(0.3, 0.45);
    const dvec3 at(rng.grid(-half_w(ze) * 0.4, half_w(ze) * 0.4),
                   rng.grid(-half_h(ze) * 0.4, half_h(ze) * 0.4), ze);
    objects.push_back({{"name", "curved-phong-" + std::to_string(count++)},
                       {"shading", "phong"},
                       {"material", material()},
                       {"transform", ojson::array({{{"translate", vec(at)}}})},
                       {"surface", {{"kind", "sphere"}, {"radius", r}, {"tessellation", 1}}}});
  }

  // Two quads side by side, parallel to the view plane, every edge through a column or row of
  // pixel centres, sharing the middle edge: E17's ties, on both sides of a shared edge.
  void aligned_quads() {
    const double ze = rng.grid(D + 1, 6);
    const int64_t i0 = rng.integer(2, W / 2 - 4), i1 = i0 + rng.integer(2, 6),
                  i2 = i1 + rng.integer(2, 6);
    const int64_t j0 = rng.integer(2, H / 2 - 2), j1 = j0 + rng.integer(3, 8);
    // E10, E14, E15 backwards: px = (xe D / (a h ze) + 1) W / 2, py = (1 - ye D / (h ze)) H / 2.
    auto xe = [&](double px) { return (2 * px - W) * h * ze / (D * H); };
    auto ye = [&](double py) { return (H - 2 * py) * h * ze / (D * H); };
    auto corner = [&](int64_t i, int64_t j) {
      return dvec3(xe(double(i) + 0.5), ye(double(j) + 0.5), ze);
    };
    polygon("aligned-left", {corner(i0, j1), corner(i0, j0), corner(i1, j0), corner(i1, j1)});
    polygon("aligned-right", {corner(i1, j1), corner(i1, j0), corner(i2, j0), corner(i2, j1)});
  }

  // Triangles round a shared centre, each sharing its edges with its neighbours (one object, shared
  // vertices).
  void fan() {
    const dvec3 c = in_view(D + 3, 8, 0.4);
    const double r = half_h(c.z) * 0.4;
    // counter-clockwise
    const double dirs[8][2] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                               {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
    ojson verts = ojson::array({vec(c)}), faces = ojson::array();
    for (const auto& d : dirs) {
      const double s = rng.grid(0.6, 1) * r;
      verts.push_back(vec(c + dvec3(d[0] * s, d[1] * s, 0)));
    }
    // Counter-clockwise round the centre is counter-clockwise as the eye sees it: wind each face
    // the other way.
    for (int k = 0; k < 8; ++k) faces.push_back(ojson::array({0, 1 + (k + 1) % 8, 1 + k}));
    objects.push_back({{"name", "fan-" + std::to_string(count++)},
                       {"shading", shading()},
                       {"material", material()},
                       {"vertices", verts},
                       {"faces", faces}});
  }
};

}  // namespace

std::optional<Difficulty> difficulty_from(const std::string& name) {
  for (Difficulty d : {Difficulty::Easy, Difficulty::Medium, Difficulty::Hard})
    if (name == to_string(d)) return d;
  return std::nullopt;
}

const char* to_string(Difficulty d) {
  switch (d) {
    case Difficulty::Easy: return "easy";
    case Difficulty::Medium: return "medium";
    case Difficulty::Hard: return "hard";
  }
  return "?";
}

ojson generate_scene(uint64_t seed, Difficulty d) {
  Gen g{Rng(seed ^ (0x9E3779B97F4A7C15ull * (uint64_t(d) + 1))), d};
  Rng& r = g.rng;
  g.W = d == Difficulty::Easy ? 48 : 64;
  g.H = d == Difficulty::Easy ? 36 : 48;
  g.D = r.pick(std::vector<double>{0.5, 1, 1.5});
  g.h = r.pick(std::vector<double>{0.375, 0.5, 0.625}) * g.D;
  g.F = double(r.integer(20, 40));
  g.easy_pieces();
  if (d != Difficulty::Easy) g.medium_pieces();
  if (d == Difficulty::Hard) g.hard_pieces();
  ojson lights = ojson::array();
  const double amb = r.grid(0.1, 0.3);
  lights.push_back({{"type", "ambient"}, {"intensity", {amb, amb, amb}}});
  lights.push_back({{"type", "point"},
                    {"position", {r.grid(-4, 4), r.grid(1, 5), r.grid(-3, 2)}},
                    {"intensity", {r.grid(0.6, 1), r.grid(0.6, 1), r.grid(0.6, 1)}}});
  if (d == Difficulty::Hard && r.chance(0.5))
    lights.push_back({{"type", "directional"},
                      {"direction", {r.grid(-1, 1), -r.grid(0.25, 1), r.grid(0.25, 1)}},
                      {"intensity", {0.5, 0.5, 0.5}}});
  ojson scene = {{"pipetrace", 1},
                 {"image", {{"width", g.W}, {"height", g.H}, {"background", {0.05, 0.05, 0.1}}}},
                 {"camera",
                  {{"eye", {0, 0, 0}},
                   {"target", {0, 0, 1}},
                   {"up", {0, 1, 0}},
                   {"D", g.D},
                   {"F", g.F},
                   {"h", g.h}}},
                 {"shading", "flat"}};
  if (d == Difficulty::Hard && r.chance(0.4)) scene["interpolation"] = "perspective";
  if (d != Difficulty::Easy) {
    g.rng = Rng(seed ^ (0xD1B54A32D192ED03ull * (uint64_t(d) + 1)));
    g.guaranteed_pieces();
  }
  scene["lights"] = lights;
  scene["objects"] = g.objects;
  return scene;
}

std::string scene_file_name(uint64_t seed, Difficulty d) {
  return std::string(to_string(d)) + "-" + std::to_string(seed) + ".json";
}

std::string scene_text(uint64_t seed, Difficulty d) {
  const ojson scene = generate_scene(seed, d);
  std::string text;
  // One object per line: a hidden test's scene stays readable when a grade is disputed.
  text = "{\n";
  bool first = true;
  for (auto it = scene.begin(); it != scene.end(); ++it) {
    text += first ? "  " : ",\n  ";
    first = false;
    text += ojson(it.key()).dump() + ": ";
    if (it.key() == "objects") {
      text += "[\n";
      for (size_t k = 0; k < it->size(); ++k)
        text += "    " + (*it)[k].dump() + (k + 1 < it->size() ? ",\n" : "\n");
      text += "  ]";
    } else {
      text += it->dump();
    }
  }
  text += "\n}\n";
  try {
    (void)parse_scene(
        text, "gen-" + std::string(to_string(d)) + "-" + std::to_string(seed) + ".json", ".");
  } catch (const std::exception& e) {
    throw std::logic_error(
        std::string("pipetrace gen made a scene its own loader refuses (a bug in gen): ") +
        e.what());
  }
  return text;
}

}  // namespace pt::grade
