#include "scene/load.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "base/newell.h"
#include "frame/image_io.h"
#include "scene/animation.h"
#include "scene/json_reader.h"
#include "scene/obj.h"
#include "scene/surfaces.h"
#include "scene/teapot.h"
#include "scene/transforms.h"

namespace pt {
namespace {

using json::Node;

// How far from the origin a world position, the eye or a light may be. The stages multiply
// coordinates (E9's Newell normal is a sum of their products, E24 squares E - P to normalise
// it): at 1e150 those stay below 1e308, at 1e307 they overflow.
constexpr double kMaxCoordinate = 1e150;
constexpr const char* kBeyond =
    "; past 1e150 the stages' products of coordinates (E9's cross products) overflow: ";
bool within(const dvec3& p) {
  // false for NaN too
  return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate &&
         std::abs(p.z) <= kMaxCoordinate;
}
// "2e+160 from the origin" (its largest coordinate), or "more than 1e308 ..." once it overflowed.
std::string how_far(const dvec3& p) {
  const double m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)
             ? Node::fmt(m) + " from the origin"
             : "more than 1e308 from the origin";
}

struct Loader {
  Scene& scene;
  std::string base_dir;

  // A value the user left out: use the default and write it down for the trace.
  template <class T>
  T defaulted(const Node& parent, const std::string& key, const T& def) {
    std::string p = parent.path().empty() ? key : parent.path() + "." + key;
    scene.defaults_applied[p] = def;
    return def;
  }

  void image(const Node& top) {
    if (!top.has("image")) {
      scene.defaults_applied["image"] = {
          {"width", scene.width}, {"height", scene.height}, {"background", {0, 0, 0}}};
      return;
    }
    Node im = top["image"];
    im.expect_object();
    im.only_keys({"width", "height", "background"});
    auto side = [&](const char* k, int def) {
      return im.has(k) ? int(im[k].integer(1, kMaxImageSide)) : defaulted(im, k, def);
    };
    scene.width = side("width", 64);
    scene.height = side("height", 48);
    if ((long long)scene.width * scene.height > kMaxImagePixels)
      im.fail("an image of " + std::to_string(scene.width) + " x " + std::to_string(scene.height) +
              " is more than the limit of " + std::to_string(kMaxImagePixels) +
              " pixels; make it smaller");
    if (im.has("background")) {
      scene.background = colour(im["background"]);
    } else {
      defaulted(im, "background", std::vector<double>{0, 0, 0});
    }
  }

  dvec3 colour(const Node& n) {
    dvec3 c = n.vec3();
    for (int i = 0; i < 3; ++i)
      if (c[i] < 0) n.fail("colour components must be >= 0 (found " + Node::fmt(c[i]) + ")");
    return c;
  }

  void camera(const Node& top) {
    Camera& c = scene.camera;
    if (!top.has("camera")) {
      scene.defaults_applied["camera"] = {{"eye", {0, 0, 0}}, {"target", {0, 0, 1}},
                                          {"up", {0, 1, 0}},  {"D", c.D},
                                          {"F", c.F},         {"h", c.h}};
      return;
    }
    Node cam = top["camera"];
    cam.expect_object();
    cam.only_keys({"eye", "target", "up", "D", "F", "h", "animate"});
    auto v3 = [&](const char* k, dvec3 def) {
      return cam.has(k) ? cam[k].vec3()
                        : (defaulted(cam, k, std::vector<double>{def.x, def.y, def.z}), def);
    };
    auto num = [&](const char* k, double def) {
      return cam.has(k) ? cam[k].number() : defaulted(cam, k, def);
    };
    c.eye = v3("eye", c.eye);
    c.target = v3("target", c.target);
    c.up = v3("up", c.up);
    c.D = num("D", c.D);
    c.F = num("F", c.F);
    c.h = num("h", c.h);
    auto at = [&](const char* key) { return cam.has(key) ? cam[key] : cam; };
    if (!(c.D > 0))
      at("D").fail("D (the view plane distance) must be > 0; found " + Node::fmt(c.D));
    if (!(c.F > c.D))
      at("F").fail("F (the far plane) must be greater than D = " + Node::fmt(c.D) + "; found " +
                   Node::fmt(c.F));
    if (!(c.h > 0))
      at("h").fail("h (the view-plane half-height) must be > 0; found " + Node::fmt(c.h));
    for (const char* k : {"eye", "target"})
      if (!within(k[0] == 'e' ? c.eye : c.target))
        at(k).fail(std::string(k) + " is " + how_far(k[0] == 'e' ? c.eye : c.target) + kBeyond +
                   "bring the scene nearer the origin");
    dvec3 n = c.target - c.eye;
    if (glm::length(n) < 1e-12)
      cam.fail("eye and target are the same point; the view direction is undefined");
    if (glm::length(c.up) < 1e-12)
      at("up").fail("up must not be the zero vector; [0, 1, 0] is the usual choice");
    // E10's entries hF/(D(F-D)) and hF/(F-D) must stay finite, and depth needs some room.
    if (c.F / c.D > 1e12)
      at("F").fail(
          "F / D is more than 1e12; no depth buffer can tell depths apart there; bring F nearer or D farther");
    if (c.h / c.D > 1e6 || c.h / c.D < 1e-6)
      at("h").fail("h / D (the tangent of half the field of view) must lie between 1e-6 and 1e6");
    const double p22 = c.h * c.F / (c.D * (c.F - c.D));
    if (!std::isfinite(p22) || !std::isfinite(c.h * c.F))
      cam.fail("D, F and h are so extreme that the perspective matrix (E10) overflows");
    if (glm::length(glm::cross(c.up, glm::normalize(n))) < 1e-9)
      cam.fail("up is parallel to the view direction (target - eye); choose an up that is not");
    if (cam.has("animate")) {
      Node a = cam["animate"];
      a.expect_object();
      a.only_keys({"eye", "target", "interpolation"});
      if (a.has("eye")) c.animation.eye = vec_keys(a["eye"], false);
      if (a.has("target")) c.animation.target = vec_keys(a["target"], false);
      c.animation.easing =
          choice(a, "interpolation", {Easing::Linear, Easing::Smooth}, Easing::Linear);
    }
  }

  // Keys [{ "t": seconds, "value": [x, y, z] }, ...] in increasing time; scale keys may give
  // one number. Every value is checked here; the frames in between are checked when drawn.
  std::vector<VecKey> vec_keys(const Node& list, bool scale) {
    list.expect_array();
    if (list.json().empty())
      list.fail("give at least one key: [{ \"t\": 0, \"value\": [x, y, z] }]");
    std::vector<VecKey> keys;
    for (size_t i = 0; i < list.json().size(); ++i) {
      Node k = list.at(i);
      k.expect_object();
      k.only_keys({"t", "value"});
      if (!k.has("t") || !k.has("value")) k.fail("a key needs \"t\" (seconds) and \"value\"");
      const double t = k["t"].number();
      if (!keys.empty() && !(t > keys.back().t))
        k["t"].fail("keys must be in increasing time; this one is not after the previous");
      const dvec3 v =
          scale && k["value"].json().is_number() ? dvec3(k["value"].number()) : k["value"].vec3();
      if (scale && (v.x == 0 || v.y == 0 || v.z == 0))
        k["value"].fail("a scale of 0 flattens the object; every factor must be non-zero");
      keys.push_back({t, v});
    }
    return keys;
  }

  std::vector<RotKey> rot_keys(const Node& list) {
    list.expect_array();
    if (list.json().empty())
      list.fail("give at least one key: [{ \"t\": 0, \"axis\": [0, 1, 0], \"degrees\": 0 }]");
    std::vector<RotKey> keys;
    for (size_t i = 0; i < list.json().size(); ++i) {
      Node k = list.at(i);
      k.expect_object();
      k.only_keys({"t", "axis", "degrees"});
      if (!k.has("t") || !k.has("axis") || !k.has("degrees"))
        k.fail("a rotation key needs \"t\", \"axis\" and \"degrees\"");
      const double t = k["t"].number();
      if (!keys.empty() && !(t > keys.back().t))
        k["t"].fail("keys must be in increasing time; this one is not after the previous");
      const dvec3 axis = k["axis"].vec3();
      if (!(glm::length(axis) > 1e-12) || !std::isfinite(glm::length(axis)))
        k["axis"].fail("the axis must be a non-zero vector");
      keys.push_back({t, glm::normalize(axis), k["degrees"].number()});
    }
    return keys;
  }

  void animate(const Node& o, Object& obj) {
    if (!o.has("animate")) return;
    Node a = o["animate"];
    a.expect_object();
    a.only_keys({"translate", "rotate", "scale", "interpolation"});
    if (a.has("translate")) obj.animation.translate = vec_keys(a["translate"], false);
    if (a.has("scale")) obj.animation.scale = vec_keys(a["scale"], true);
    if (a.has("rotate")) obj.animation.rotate = rot_keys(a["rotate"]);
    obj.animation.easing =
        choice(a, "interpolation", {Easing::Linear, Easing::Smooth}, Easing::Linear);
  }

  void animation(const Node& top) {
    if (!top.has("animation")) return;
    Node a = top["animation"];
    a.expect_object();
    a.only_keys({"fps", "frames"});
    scene.fps = a.has("fps") ? a["fps"].number_in(
                                   1e-3, 1e4, "frames per second must lie between 0.001 and 10000")
                             : defaulted(a, "fps", 24.0);
    if (a.has("frames")) {
      Node f = a["frames"];
      if (!f.json().is_array() || f.json().size() != 2)
        f.fail("expected [first, last], e.g. [0, 47]");
      scene.first_frame = int(f.at(0).integer(0, 1000000));
      scene.last_frame = int(f.at(1).integer(scene.first_frame, 1000000));
    } else {
      defaulted(a, "frames", std::vector<int>{0, 0});
    }
  }

  Shading shading_of(const Node& n) {
    std::string s = n.string();
    if (auto e = from_string(s, {Shading::None, Shading::Flat, Shading::Gouraud, Shading::Phong}))
      return *e;
    n.fail("expected one of \"none\", \"flat\", \"gouraud\", \"phong\"; found \"" + s + "\"");
  }

  void shading(const Node& top) {
    if (!top.has("shading")) {
      defaulted(top, "shading", std::string("flat"));
      scene.shading = Shading::Flat;
    } else {
      scene.shading = shading_of(top["shading"]);
    }
    scene.interpolation =
        choice(top, "interpolation", {Interpolation::Affine, Interpolation::Perspective},
               Interpolation::Affine);
  }

  // The accuracy knobs: { "raster": { "arithmetic": ... }, "depth": { "format": ... } }.
  template <class E>
  E choice(const Node& parent, const char* key, std::initializer_list<E> options, E def) {
    if (!parent.has(key)) {
      defaulted(parent, key, std::string(to_string(def)));
      return def;
    }
    const std::string v = parent[key].string();
    if (auto e = from_string(v, options)) return *e;
    std::string list;
    for (E e : options) list += std::string(list.empty() ? "" : ", ") + "\"" + to_string(e) + "\"";
    parent[key].fail("expected one of " + list + "; found \"" + v + "\"");
  }

  void knobs(const Node& top) {
    auto section = [&](const char* name, std::initializer_list<const char*> keys) {
      if (!top.has(name)) {
        scene.defaults_applied[name] = ojson::object();
        return std::optional<Node>();
      }
      Node n = top[name];
      n.expect_object();
      n.only_keys(keys);
      return std::optional<Node>(n);
    };
    if (auto r = section("raster", {"arithmetic", "samples"})) {
      scene.arithmetic =
          choice(*r, "arithmetic", {Arithmetic::Exact, Arithmetic::Float, Arithmetic::Double},
                 Arithmetic::Exact);
      samples(*r);
    } else {
      scene.defaults_applied["raster"]["arithmetic"] = "exact";
      scene.defaults_applied["raster"]["samples"] = 1;
    }
    if (auto d = section("depth", {"format"}))
      scene.depth_format =
          choice(*d, "format", {DepthFormat::Float32, DepthFormat::Unorm16, DepthFormat::Unorm24},
                 DepthFormat::Float32);
    else
      scene.defaults_applied["depth"]["format"] = "float32";
  }

  // Samples per pixel on an ordered grid: the stages draw on an image sample_side() times larger
  // each way, and every pixel is the mean of its samples.
  void samples(const Node& r) {
    if (!r.has("samples")) {
      defaulted(r, "samples", 1);
      return;
    }
    const long long n = r["samples"].integer(1, 16);
    if (n != 1 && n != 4 && n != 16)
      r["samples"].fail("expected 1, 4 or 16 samples per pixel (a 1x1, 2x2 or 4x4 grid); found " +
                        std::to_string(n));
    try {
      scene.set_samples(int(n));
    } catch (const InputError& e) {
      r["samples"].fail(e.what());
    }
  }

  void lights(const Node& top) {
    if (!top.has("lights")) {
      defaulted(top, "lights", ojson::array());
      return;
    }
    Node ls = top["lights"];
    ls.expect_array();
    for (size_t i = 0; i < ls.json().size(); ++i) {
      Node l = ls.at(i);
      l.expect_object();
      if (!l.has("type"))
        l.fail("missing \"type\": one of \"ambient\", \"point\", \"directional\"");
      std::string t = l["type"].string();
      Light light;
      if (t == "ambient") {
        l.only_keys({"type", "intensity"});
        light.type = Light::Ambient;
      } else if (t == "point") {
        l.only_keys({"type", "intensity", "position"});
        light.type = Light::Point;
        if (!l.has("position")) l.fail("a point light needs \"position\": [x, y, z]");
        light.position = l["position"].vec3();
      } else if (t == "directional") {
        l.only_keys({"type", "intensity", "direction"});
        light.type = Light::Directional;
        if (!l.has("direction"))
          l.fail("a directional light needs \"direction\": [x, y, z], the way the light travels");
        light.direction = l["direction"].vec3();
        if (glm::length(light.direction) < 1e-12)
          l["direction"].fail("the direction must not be zero");
        light.direction = glm::normalize(light.direction);
      } else {
        l["type"].fail("expected \"ambient\", \"point\" or \"directional\"; found \"" + t + "\"");
      }
      light.intensity = l.has("intensity")
                            ? colour(l["intensity"])
                            : (defaulted(l, "intensity", std::vector<double>{1, 1, 1}), dvec3(1));
      scene.lights.push_back(light);
    }
  }

  // A child's material changes only the keys it names; a root object's missing keys take
  // the defaults, and each default is written down.
  Material material(const Node& o, const Material& inherited, bool root) {
    if (!o.has("material")) return root ? scene_material_default(o) : inherited;
    Node m = o["material"];
    m.expect_object();
    m.only_keys({"color", "colour", "ka", "kd", "ks", "n", "texture"});
    Material mat = inherited;
    if (root) {
      if (!m.has("color") && !m.has("colour"))
        defaulted(m, "color", std::vector<double>{mat.colour.x, mat.colour.y, mat.colour.z});
      for (auto [key, value] :
           {std::pair{"ka", mat.ka}, {"kd", mat.kd}, {"ks", mat.ks}, {"n", mat.n}})
        if (!m.has(key)) defaulted(m, key, value);
    }
    if (m.has("color") && m.has("colour")) m.fail("give \"color\" or \"colour\", not both");
    if (m.has("color")) mat.colour = colour(m["color"]);
    if (m.has("colour")) mat.colour = colour(m["colour"]);
    auto k = [&](const char* key, double& v) {
      if (m.has(key)) v = m[key].number_in(0, 1e6, "reflection coefficients must be >= 0");
    };
    k("ka", mat.ka);
    k("kd", mat.kd);
    k("ks", mat.ks);
    if (m.has("n")) mat.n = m["n"].number_in(0, 1e6, "the specular exponent n must be >= 0");
    if (m.has("texture")) mat.texture = texture(m["texture"]);
    return mat;
  }

  // { "file": "wood.png" } or { "checker": { ... } }, each with an optional "sampling".
  std::shared_ptr<const Texture> texture(const Node& t) {
    t.expect_object();
    t.only_keys({"file", "checker", "sampling"});
    if (t.has("file") == t.has("checker"))
      t.fail("give either \"file\": \"image.png\" or \"checker\": { ... }");
    Texture tex;
    tex.sampling =
        choice(t, "sampling", {Sampling::Nearest, Sampling::Bilinear}, Sampling::Bilinear);
    if (t.has("file")) {
      std::filesystem::path p = t["file"].string();
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      tex.source = t["file"].string();
      std::string problem =
          read_rgb_image(p.string(), kMaxTexturePixels, tex.width, tex.height, tex.rgb);
      if (!problem.empty()) t["file"].fail(p.string() + ": " + problem);
      return std::make_shared<const Texture>(std::move(tex));
    }
    Node c = t["checker"];
    c.expect_object();
    c.only_keys({"squares", "size", "colours", "colors"});
    const int squares =
        c.has("squares") ? int(c["squares"].integer(1, 1024)) : defaulted(c, "squares", 8);
    const int size = c.has("size") ? int(c["size"].integer(1, 1024)) : defaulted(c, "size", 64);
    if (size % squares)
      c.fail("size (" + std::to_string(size) + " texels) must be a multiple of squares (" +
             std::to_string(squares) + ")");
    dvec3 colours[2] = {dvec3(0.9), dvec3(0.1)};
    if (c.has("colours") && c.has("colors")) c.fail("give \"colours\" or \"colors\", not both");
    if (c.has("colours") || c.has("colors")) {
      Node cs = c[c.has("colours") ? "colours" : "colors"];
      if (!cs.json().is_array() || cs.json().size() != 2)
        cs.fail("expected two colours [[r, g, b], [r, g, b]]");
      colours[0] = colour(cs.at(0)), colours[1] = colour(cs.at(1));
    } else {
      defaulted(c, "colours", std::vector<std::vector<double>>{{0.9, 0.9, 0.9}, {0.1, 0.1, 0.1}});
    }
    tex.source = "checker";
    tex.width = tex.height = size;
    const int per = size / squares;
    for (int row = 0; row < size; ++row)
      for (int col = 0; col < size; ++col) {
        // Square (0, 0), at u = v = 0 (the bottom-left), has the first colour.
        const dvec3& k = colours[(col / per + (size - 1 - row) / per) % 2];
        tex.rgb.insert(tex.rgb.end(), {float(k.r), float(k.g), float(k.b)});
      }
    return std::make_shared<const Texture>(std::move(tex));
  }

  void transform(const Node& o, Object& obj) {
    if (!o.has("transform")) return;
    Node ts = o["transform"];
    ts.expect_array();
    for (size_t i = 0; i < ts.json().size(); ++i) {
      Node t = ts.at(i);
      t.expect_object();
      if (t.json().size() != 1)
        t.fail("each transform step is one key, e.g. { \"rotate_y\": 30 }; found " + t.brief());
      t.only_keys({"translate", "scale", "rotate_x", "rotate_y", "rotate_z", "matrix"});
      TransformStep step;
      step.kind = t.json().begin().key();
      Node v = t[step.kind];
      step.value = v.json();
      if (step.kind == "translate") {
        step.matrix = translation(v.vec3());
      } else if (step.kind == "scale") {
        dvec3 s = v.json().is_number() ? dvec3(v.number()) : v.vec3();
        if (s.x == 0 || s.y == 0 || s.z == 0)
          v.fail("a scale of 0 flattens the object; every factor must be non-zero");
        step.matrix = scaling(s);
      } else if (step.kind == "matrix") {
        step.matrix = matrix_rows(v);
      } else {
        step.matrix = rotation(step.kind.back(), v.number());
      }
      obj.transform.push_back(step);
      obj.local = step.matrix * obj.local;  // E5: M = Mn ... M2 M1, M1 applied first
    }
  }

  dmat4 matrix_rows(const Node& v) {
    if (!v.json().is_array() || v.json().size() != 4)
      v.fail("expected 4 rows of 4 numbers, row by row");
    dmat4 m(1.0);
    for (int r = 0; r < 4; ++r) {
      Node row = v.at(r);
      if (!row.json().is_array() || row.json().size() != 4) row.fail("expected a row of 4 numbers");
      for (int c = 0; c < 4; ++c) m[c][r] = row.at(c).number();  // GLM is column-major
    }
    if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
      v.fail("the last row must be [0, 0, 0, 1]: a modelling matrix is affine");
    if (std::abs(glm::determinant(dmat3(m))) < 1e-12)
      v.fail("the matrix is singular (determinant 0)");
    return m;
  }

  // { "surface": { "kind": "sphere" | "teapot" | "bezier", ... } }: a curved surface,
  // tessellated into triangles here (scene/surfaces.h).
  void surface(const Node& o, Object& obj) {
    for (const char* key : {"vertices", "faces", "mesh", "normals", "uv"})
      if (o.has(key))
        o.fail(std::string("give either \"surface\" or \"") + key +
               "\", not both: a surface makes its own polygons" +
               (std::string(key) == "normals"
                    ? " (choose its normals with \"surface\": { \"normals\": \"exact\" })"
                    : ""));
    Node s = o["surface"];
    s.expect_object();
    if (!s.has("kind")) s.fail("missing \"kind\": one of \"sphere\", \"teapot\", \"bezier\"");
    Surface surf;
    surf.name = s["kind"].string();
    if (surf.name == "sphere") {
      s.only_keys({"kind", "radius", "tessellation", "normals"});
      surf.kind = Surface::Sphere;
      surf.radius = s.has("radius") ? s["radius"].number() : defaulted(s, "radius", 1.0);
      if (!(surf.radius >= 1e-150 && surf.radius <= 1e150))
        s["radius"].fail("the radius must be > 0 (and between 1e-150 and 1e150); found " +
                         Node::fmt(surf.radius));
    } else if (surf.name == "teapot") {
      s.only_keys({"kind", "tessellation", "normals"});
      surf.kind = Surface::Bezier;
      surf.patches = teapot_patches();
    } else if (surf.name == "bezier") {
      s.only_keys({"kind", "patches", "tessellation", "normals"});
      surf.kind = Surface::Bezier;
      surf.patches = patches(s);
    } else {
      s["kind"].fail("expected one of \"sphere\", \"teapot\", \"bezier\"; found \"" + surf.name +
                     "\"");
    }
    surface_options(s, surf);
    if (obj.material.texture) refuse_texture(o);
    obj.surface = std::move(surf);
    tessellate(obj);
  }

  // A surface's "tessellation" (checked against the triangle cap) and "normals".
  void surface_options(const Node& s, Surface& surf) {
    const bool sphere = surf.kind == Surface::Sphere;
    if (s.has("tessellation")) {
      Node t = s["tessellation"];
      surf.tessellation =
          int(t.integer(1, sphere ? kMaxSphereTessellation : kMaxPatchTessellation));
      if (std::string problem = tessellation_problem(surf, surf.tessellation); !problem.empty())
        t.fail(problem);
    } else {
      surf.tessellation = defaulted(s, "tessellation", sphere ? 8 : 4);
    }
    if (!s.has("normals")) {
      defaulted(s, "normals", std::string("averaged"));
      return;
    }
    const std::string n = s["normals"].string();
    if (n != "averaged" && n != "exact")
      s["normals"].fail(
          "expected \"averaged\" (E23, from the polygons around each vertex) or \"exact\" (the surface's own); found \"" +
          n + "\"");
    surf.exact_normals = n == "exact";
  }

  [[noreturn]] void refuse_texture(const Node& o) {
    const bool own = o.has("material") && o["material"].has("texture");
    (own ? o["material"] : o)
        .fail(
            std::string(
                "a curved surface has no texture coordinates, so it cannot take a texture; ") +
            (own ? "remove \"texture\" from its material"
                 : "it inherits its parent's texture (a child cannot take it away): make it a child of an untextured object"));
  }

  // Bicubic patches: [[16 points [x, y, z]], ...], each row by row (scene/bezier.h).
  std::vector<Patch> patches(const Node& s) {
    if (!s.has("patches"))
      s.fail("a \"bezier\" surface needs \"patches\": [[16 control points [x, y, z]], ...]");
    Node ps = s["patches"];
    ps.expect_array();
    if (ps.json().empty()) ps.fail("give at least one patch of 16 control points");
    std::vector<Patch> list;
    for (size_t i = 0; i < ps.json().size(); ++i) {
      Node p = ps.at(i);
      p.expect_array();
      if (p.json().size() != 16)
        p.fail("a bicubic patch has exactly 16 control points (4 rows of 4), found " +
               std::to_string(p.json().size()));
      Patch patch;
      for (size_t k = 0; k < 16; ++k) patch[k] = p.at(k).vec3();
      list.push_back(patch);
    }
    return list;
  }

  void geometry(const Node& o, Object& obj) {
    if (o.has("surface")) return surface(o, obj);
    bool inline_mesh = o.has("vertices") || o.has("faces");
    if (inline_mesh && o.has("mesh"))
      o.fail("give either \"vertices\" and \"faces\" or \"mesh\", not both");
    if (o.has("mesh")) {
      std::filesystem::path p = o["mesh"].string();
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      load_obj(p.string(), scene.file + ": " + o.path() + ".mesh", obj);
      return;
    }
    if (!inline_mesh) return;  // a pure group node: only children
    if (!o.has("vertices") || !o.has("faces"))
      o.fail("an inline mesh needs both \"vertices\" and \"faces\"");
    Node vs = o["vertices"];
    vs.expect_array();
    for (size_t i = 0; i < vs.json().size(); ++i) obj.vertices.push_back(vs.at(i).vec3());
    if (obj.vertices.empty()) vs.fail("the vertex list is empty; faces need vertices to index");
    Node fs = o["faces"];
    fs.expect_array();
    obj.face_offsets.push_back(0);
    for (size_t f = 0; f < fs.json().size(); ++f) {
      Node face = fs.at(f);
      face.expect_array();
      if (face.json().size() < 3) face.fail("a polygon needs at least 3 vertex indices");
      for (size_t k = 0; k < face.json().size(); ++k)
        obj.corners.push_back(uint32_t(face.at(k).integer(0, (long long)obj.vertices.size() - 1)));
      obj.face_offsets.push_back(uint32_t(obj.corners.size()));
      check_polygon(obj, f, face);
    }
  }

  // Optional per-vertex data beside an inline mesh: "normals" (model space) and "uv".
  void per_vertex(const Node& o, Object& obj) {
    auto list = [&](const char* key) {
      Node n = o[key];
      if (o.has("mesh"))
        n.fail(std::string("a mesh file brings its own ") + key +
               " (vn / vt lines); give them there");
      n.expect_array();
      if (n.json().size() != obj.vertices.size())
        n.fail("expected one entry per vertex (" + std::to_string(obj.vertices.size()) +
               "), found " + std::to_string(n.json().size()));
      return n;
    };
    if (o.has("normals")) {
      Node ns = list("normals");
      for (size_t i = 0; i < ns.json().size(); ++i) {
        obj.normals.push_back(ns.at(i).vec3());
        if (glm::length(obj.normals.back()) < 1e-12)
          ns.at(i).fail("a normal must not be the zero vector");
      }
    }
    if (o.has("uv")) {
      Node us = list("uv");
      for (size_t i = 0; i < us.json().size(); ++i) {
        Node u = us.at(i);
        if (!u.json().is_array() || u.json().size() != 2)
          u.fail("expected [u, v], found " + u.brief());
        obj.uv.push_back({u.at(0).number(), u.at(1).number()});
      }
    }
    if (obj.material.texture && obj.face_count() && obj.uv.empty())
      o.fail(
          o.has("mesh")
              ? "its material has a texture, but its mesh file gives no texture coordinates on every corner: add \"vt u v\" lines and name them in every face (f v/vt ...)"
              : "its material has a texture, but it has no texture coordinates: add \"uv\": [[u, v], ...], one per vertex");
  }

  void check_polygon(const Object& obj, size_t f, const Node& face) {
    std::vector<dvec3> p;
    for (uint32_t k = obj.face_offsets[f]; k < obj.face_offsets[f + 1]; ++k)
      p.push_back(obj.vertices[obj.corners[k]]);
    std::string problem = polygon_problem(p);
    if (!problem.empty()) face.fail(problem);
  }

  void object(const Node& o, int parent, const Object* up) {
    o.expect_object();
    o.only_keys({"name", "vertices", "faces", "normals", "uv", "mesh", "transform", "animate",
                 "material", "shading", "children", "cull", "front_face", "surface"});
    Object obj;
    obj.path = o.path();
    obj.parent = parent;
    obj.name = o.has("name") ? o["name"].string() : o.path();
    obj.material = material(o, up ? up->material : Material{}, up == nullptr);
    obj.shading = o.has("shading") ? shading_of(o["shading"]) : (up ? up->shading : scene.shading);
    obj.cull = o.has("cull") ? o["cull"].boolean() : (up ? up->cull : scene_cull);
    obj.front_ccw =
        o.has("front_face") ? winding(o["front_face"]) : (up ? up->front_ccw : scene_ccw);
    transform(o, obj);
    obj.still = obj.local;
    animate(o, obj);
    geometry(o, obj);
    per_vertex(o, obj);
    int me = int(scene.objects.size());
    scene.objects.push_back(std::move(obj));
    if (!o.has("children")) return;
    Node ch = o["children"];
    ch.expect_array();
    for (size_t i = 0; i < ch.json().size(); ++i) object(ch.at(i), me, &scene.objects[me]);
  }

  Material scene_material_default(const Node& o) {
    if (!o.has("material")) {
      Material m;
      scene.defaults_applied[o.path() + ".material"] = {
          {"color", {m.colour.x, m.colour.y, m.colour.z}},
          {"ka", m.ka},
          {"kd", m.kd},
          {"ks", m.ks},
          {"n", m.n}};
    }
    return Material{};
  }

  bool winding(const Node& n) {
    std::string w = n.string();
    if (w != "cw" && w != "ccw") n.fail("expected \"cw\" or \"ccw\"; found \"" + w + "\"");
    return w == "ccw";
  }

  bool scene_cull = true, scene_ccw = false;

  void load(const Node& top) {
    top.expect_object();
    top.only_keys({"pipetrace", "image", "camera", "shading", "interpolation", "raster", "depth",
                   "lights", "objects", "cull", "front_face", "animation"});
    if (!top.has("pipetrace")) top.fail("missing \"pipetrace\": 1 (the scene format version)");
    if (!top["pipetrace"].json().is_number() || top["pipetrace"].json() != 1)
      top["pipetrace"].fail("this pipetrace reads scene format 1; found " +
                            top["pipetrace"].brief());
    image(top);
    animation(top);
    camera(top);
    shading(top);
    knobs(top);
    lights(top);
    scene_cull = top.has("cull") ? top["cull"].boolean() : defaulted(top, "cull", true);
    scene_ccw = top.has("front_face") ? winding(top["front_face"])
                                      : (defaulted(top, "front_face", std::string("cw")), false);
    if (!top.has("objects")) top.fail("missing \"objects\": [ ... ]");
    Node os = top["objects"];
    os.expect_array();
    for (size_t i = 0; i < os.json().size(); ++i) object(os.at(i), -1, nullptr);
  }
};

}  // namespace

// Finite numbers can still overflow when multiplied (scale 1e300 twice): refuse a scene whose
// matrices are not finite or whose world positions are too far out, before any stage sees a NaN.
namespace {
// Which keys made an object's matrix: its transform list, or its keys at this frame too. Only
// a scale can make the determinant 0, so a shrinking animated object is blamed on its scale.
std::string where(const Object& obj, bool shrink) {
  if (!obj.state) return ".transform: the transforms";
  if (shrink && !obj.animation.scale.empty())
    return ".animate.scale: the animated scale (with the transforms)";
  return ".animate: the animated keys at this frame, with the transforms,";
}

}  // namespace

void check_world_finite(const Scene& scene) {
  const std::vector<dmat4> world = world_matrices(scene);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(world[o][c][r]))
          throw InputError(scene.file + ": " + obj.path + where(obj, false) +
                           " multiply to a matrix with entries beyond 1e308; use smaller factors");
    // E8 divides by the determinant: a product that underflows to 0 has no normal matrix.
    if (std::abs(glm::determinant(dmat3(world[o]))) < 1e-200)
      throw InputError(
          scene.file + ": " + obj.path + where(obj, true) +
          " shrink the object to nothing (determinant below 1e-200); use larger factors" +
          (obj.state ? " (an animated scale must not pass through 0 between its keys)" : ""));
    for (size_t v = 0; v < obj.vertices.size(); ++v) {
      const dvec4 p = world[o] * dvec4(obj.vertices[v], 1.0);
      if (!within(dvec3(p)))
        throw InputError(scene.file + ": " + obj.path + ".vertices[" + std::to_string(v) +
                         "]: its transforms place it " + how_far(dvec3(p)) + kBeyond +
                         "use smaller coordinates or factors");
    }
  }
  // The eye and the lights enter the same products (E6's E - P, E24's L - P).
  const Camera& c = scene.camera;
  for (const auto& [name, point] : {std::pair{"eye", c.eye}, std::pair{"target", c.target}})
    if (!within(point))
      throw InputError(
          scene.file + ": camera." + name +
          (c.animation.eye.empty() && c.animation.target.empty() ? "" : " (at this frame)") +
          " is " + how_far(point) + kBeyond + "bring the scene nearer the origin");
  for (size_t l = 0; l < scene.lights.size(); ++l)
    if (scene.lights[l].type == Light::Point && !within(scene.lights[l].position))
      throw InputError(scene.file + ": lights[" + std::to_string(l) + "].position is " +
                       how_far(scene.lights[l].position) + kBeyond + "bring the light nearer");
}

std::string polygon_problem(const std::vector<dvec3>& corners) {
  const size_t n = corners.size();
  // Judge the shape, not its size: move corner 0 to the origin and scale the polygon to ~1.
  double extent = 0;
  for (const dvec3& v : corners)
    for (int c = 0; c < 3; ++c) extent = std::max(extent, std::abs(v[c] - corners[0][c]));
  std::vector<dvec3> p;
  for (const dvec3& v : corners) p.push_back(extent > 0 ? (v - corners[0]) / extent : dvec3(0.0));
  for (size_t k = 0; k < n; ++k)
    if (corners[k] == corners[(k + 1) % n])
      return "corners " + std::to_string(k) + " and " + std::to_string((k + 1) % n) +
             " are the same point; remove the repeat";
  double size = 0;
  size_t far = 0;
  for (size_t k = 0; k < n; ++k)
    if (double d = glm::length(p[k] - p[0]); d > size) size = d, far = k;
  const dvec3 axis = (p[far] - p[0]) / size;
  bool collinear = true;
  for (const dvec3& v : p) collinear &= glm::length(glm::cross(v - p[0], axis)) <= 1e-9 * size;
  if (collinear) return "";  // zero area: accepted, and draws nothing
  if (n == 3) return "";
  dvec3 normal = newell_normal(p);
  if (glm::length(normal) <= 1e-12 * size * size)
    return "the polygon is not convex: it crosses itself (its signed area is zero); give its corners in order around it";
  normal = glm::normalize(normal);
  // Convex and simple: every corner turns the same way, and the turns add up to one full turn
  // (a pentagram turns the same way at every corner too, but twice round).
  double turning = 0;
  for (size_t k = 0; k < n; ++k) {
    if (std::abs(glm::dot(p[k] - p[0], normal)) > 1e-6 * size)
      return "the polygon is not planar (corner " + std::to_string(k) +
             " is off the plane of the others); split it into triangles";
    const dvec3 a = p[(k + 1) % n] - p[k], b = p[(k + 2) % n] - p[(k + 1) % n];
    const double sin_turn = glm::dot(glm::cross(a, b), normal);
    if (sin_turn < -1e-9 * glm::length(a) * glm::length(b))
      return "the polygon is not convex (it turns the other way at corner " +
             std::to_string((k + 1) % n) + "); split it into convex polygons";
    turning += std::atan2(sin_turn, glm::dot(a, b));
  }
  if (std::abs(turning - 2 * std::numbers::pi) > 1e-6)
    return "the polygon is not convex: it winds round more than once, like a star; split it into convex polygons";
  return "";
}

Scene parse_scene(const std::string& text, const std::string& file, const std::string& base_dir) {
  Scene scene;
  scene.file = file;
  const ojson j = json::read_json_document(text, file);
  Loader loader{scene, base_dir};
  loader.load(json::Node(j, "", file));
  check_world_finite(scene);
  // a still render shows the first frame
  if (scene.animated()) scene = scene_at_frame(scene, scene.first_frame);
  scene.source = j;
  if (scene.polygon_count() == 0)
    throw InputError(file + ": objects: the scene has no polygons to draw");
  return scene;
}

Scene load_scene(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file; check the path");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": is a folder; give the scene's .json file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read (permissions?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string base = std::filesystem::path(path).parent_path().string();
  return parse_scene(ss.str(), path, base.empty() ? "." : base);
}

}  // namespace pt
