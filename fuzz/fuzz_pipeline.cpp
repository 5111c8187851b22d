// libFuzzer target: the bytes choose a scene (random geometry, camera, image size, accuracy
// knobs, culling), which is written as JSON text and read back through pt::parse_scene so the
// scene validation applies, then drawn with make_plan + run_pipeline. A scene the validator
// refuses is simply skipped. Findings: a crash or sanitizer error, a NaN in Frame.rgb or
// Frame.depth, a depth outside [0, 1] (see fuzz_common.h).
#include <array>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "fuzz_common.h"

namespace {

using pt::ojson;

class Gen {
 public:
  Gen(const uint8_t* data, size_t size) : in_(data, size) {}

  bool flag() { return in_.ConsumeBool(); }
  template <class T>
  T pick(T lo, T hi) {
    return in_.ConsumeIntegralInRange<T>(lo, hi);
  }
  double range(double lo, double hi) { return in_.ConsumeFloatingPointInRange<double>(lo, hi); }

  // One coordinate: mostly ordinary values, some huge, tiny, negative, or any finite bit pattern.
  double number() {
    static const double kSpecial[] = {0.0,     -0.0,   1.0,     -1.0,     0.5,        1.0 / 3.0,
                                      1e-8,    -1e-8,  1e-300,  -1e-300,  5e-324,     -5e-324,
                                      DBL_MIN, 1e8,    -1e8,    1e15,     1e154,      -1e154,
                                      1e300,   -1e300, DBL_MAX, -DBL_MAX, 16777217.0, 0.1};
    switch (pick<int>(0, 9)) {
      case 0:
      case 1:
      case 2: return double(pick<int>(-8, 8));
      case 3:
      case 4: return range(-10.0, 10.0);
      case 5: return range(-1e6, 1e6);
      case 6: return kSpecial[pick<size_t>(0, std::size(kSpecial) - 1)];
      case 7: {
        uint32_t bits = in_.ConsumeIntegral<uint32_t>();
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return std::isfinite(f) ? double(f) : (f > 0 ? DBL_MAX : -DBL_MAX);
      }
      case 8: {
        uint64_t bits = in_.ConsumeIntegral<uint64_t>();
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return std::isfinite(d) ? d : (d > 0 ? DBL_MAX : -DBL_MAX);
      }
      default: return range(-1.0, 1.0) * std::ldexp(1.0, pick<int>(-1074, 1023));
    }
  }
  ojson vec() { return {number(), number(), number()}; }
  // A positive number, ordinary or extreme: valid for D, h and scale factors.
  double positive() {
    static const double kSpecial[] = {1e-300, 5e-324, 1e-9, 1e-3, 1.0, 1e3, 1e9, 1e300, DBL_MAX};
    switch (pick<int>(0, 3)) {
      case 0: return kSpecial[pick<size_t>(0, std::size(kSpecial) - 1)];
      case 1: return std::ldexp(range(1.0, 2.0), pick<int>(-1074, 1023));
      default: return range(0.01, 10.0);
    }
  }
  ojson colour(double hi) { return {range(0, hi), range(0, hi), range(0, hi)}; }

  ojson camera() {
    ojson c = ojson::object();
    switch (pick<int>(0, 3)) {
      case 0: c = {{"eye", {0, 0, -5}}, {"target", {0, 0, 0}}}; break;  // the lesson's view
      case 1: break;                                                    // every default
      case 2: c["eye"] = vec(), c["target"] = {0, 0, 0}; break;
      default: c["eye"] = vec(), c["target"] = vec(); break;
    }
    if (flag()) c["up"] = flag() ? vec() : ojson{0, 1, 0};
    if (flag()) {
      const double D = positive();
      double F;
      switch (pick<int>(0, 3)) {
        case 0: F = std::nextafter(D, DBL_MAX); break;  // the thinnest view volume there is
        case 1: F = D * range(1.0, 1e6); break;
        case 2: F = D + positive(); break;
        default: F = D * 20; break;
      }
      c["D"] = D, c["F"] = F;  // F <= D (an overflow, a rounding) is refused by the validator
    }
    if (flag()) c["h"] = positive();
    return c;
  }

  ojson transform() {
    ojson steps = ojson::array();
    for (int n = pick<int>(0, 3); n > 0; --n) {
      switch (pick<int>(0, 4)) {
        case 0: steps.push_back({{"translate", vec()}}); break;
        case 1:
          steps.push_back({{"scale", flag() ? ojson(positive() * (flag() ? 1 : -1)) : vec()}});
          break;
        case 2: steps.push_back({{"rotate_x", number()}}); break;
        case 3: steps.push_back({{"rotate_y", range(-360, 360)}}); break;
        default: steps.push_back({{"rotate_z", pick<int>(-4, 4) * 90}}); break;
      }
    }
    return steps;
  }

  // Vertices as decoded numbers; faces are triangles of existing vertices, parallelograms and
  // regular polygons (new vertices, planar and convex up to rounding), so many pass validation.
  ojson object(int index) {
    ojson o = {{"name", "o" + std::to_string(index)}};
    std::vector<std::array<double, 3>> v;
    auto add = [&](std::array<double, 3> p) {
      v.push_back(p);
      return uint32_t(v.size() - 1);
    };
    for (int n = pick<int>(3, 10); n > 0; --n) add({number(), number(), number()});
    ojson faces = ojson::array();
    for (int f = pick<int>(1, 6); f > 0; --f) {
      const auto any = [&] { return pick<uint32_t>(0, uint32_t(v.size() - 1)); };
      switch (pick<int>(0, 3)) {
        case 0:
        case 1: faces.push_back({any(), any(), any()}); break;
        case 2: {
          const uint32_t a = any(), b = any(), c = any();
          const auto &A = v[a], &B = v[b], &C = v[c];
          const uint32_t d = add({A[0] + C[0] - B[0], A[1] + C[1] - B[1], A[2] + C[2] - B[2]});
          faces.push_back({a, b, c, d});
          break;
        }
        default: {
          const auto C = v[any()];
          const double r = std::abs(number());
          const int k = pick<int>(3, 8);
          const int axis = pick<int>(0, 2);
          ojson face = ojson::array();
          for (int i = 0; i < k; ++i) {
            const double t = 2 * std::numbers::pi * i / k;
            std::array<double, 3> p = C;
            p[(axis + 1) % 3] += r * std::cos(t), p[(axis + 2) % 3] += r * std::sin(t);
            face.push_back(add(p));
          }
          faces.push_back(face);
        }
      }
    }
    ojson verts = ojson::array();
    for (const auto& p : v) verts.push_back({p[0], p[1], p[2]});
    o["vertices"] = verts, o["faces"] = faces;
    if (flag()) o["transform"] = transform();
    if (flag()) o["cull"] = flag();
    if (flag()) o["front_face"] = flag() ? "cw" : "ccw";
    if (flag())
      o["material"] = {{"color", colour(1)},
                       {"ka", range(0, 1)},
                       {"kd", range(0, 1)},
                       {"ks", range(0, 1)},
                       {"n", flag() ? range(0, 100) : positive()}};
    static const char* kShading[] = {"none", "flat", "gouraud", "phong"};
    if (flag()) o["shading"] = kShading[pick<int>(0, 3)];
    if (flag()) {  // a checkerboard, and texture coordinates of any size
      ojson uv = ojson::array();
      for (size_t i = 0; i < v.size(); ++i) uv.push_back({number(), number()});
      o["uv"] = uv;
      if (!o.contains("material")) o["material"] = ojson::object();
      o["material"]["texture"] = {
          {"checker", {{"squares", 1 << pick<int>(0, 2)}, {"size", 4 * pick<int>(1, 4)}}},
          {"sampling", flag() ? "nearest" : "bilinear"}};
    }
    if (flag()) {  // vertex normals of any direction and size (zero ones are refused)
      ojson normals = ojson::array();
      for (size_t i = 0; i < v.size(); ++i) normals.push_back(vec());
      o["normals"] = normals;
    }
    return o;
  }

  ojson scene() {
    ojson s = {{"pipetrace", 1}};
    if (flag())
      s["image"] = {{"width", 32}, {"height", 24}};
    else
      s["image"] = {
          {"width", pick<int>(1, 40)}, {"height", pick<int>(1, 40)}, {"background", colour(1)}};
    s["camera"] = camera();
    static const char* kShading[] = {"none", "flat", "gouraud", "phong"};
    s["shading"] = kShading[pick<int>(0, 3)];
    s["interpolation"] = flag() ? "affine" : "perspective";
    static const char* kArith[] = {"exact", "float", "double"};
    static const char* kDepth[] = {"float32", "unorm16", "unorm24"};
    s["raster"] = {{"arithmetic", kArith[pick<int>(0, 2)]}};
    s["depth"] = {{"format", kDepth[pick<int>(0, 2)]}};
    s["cull"] = flag();
    if (flag()) s["front_face"] = flag() ? "cw" : "ccw";
    ojson lights = ojson::array();
    for (int n = pick<int>(0, 2); n > 0; --n) {
      switch (pick<int>(0, 2)) {
        case 0: lights.push_back({{"type", "ambient"}, {"intensity", colour(1)}}); break;
        case 1:
          lights.push_back({{"type", "point"}, {"position", vec()}, {"intensity", colour(2)}});
          break;
        default:
          lights.push_back(
              {{"type", "directional"}, {"direction", vec()}, {"intensity", colour(2)}});
          break;
      }
    }
    s["lights"] = lights;
    ojson objects = ojson::array();
    for (int n = pick<int>(1, 3), i = 0; i < n; ++i) objects.push_back(object(i));
    s["objects"] = objects;
    return s;
  }

 private:
  FuzzedDataProvider in_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = Gen(data, size).scene().dump();
  // to see a reproducer's scene
  static const bool show = std::getenv("PIPETRACE_FUZZ_SHOW") != nullptr;
  if (show) std::fprintf(stderr, "%s\n", text.c_str());
  pt::Scene scene;
  try {
    scene = pt::parse_scene(text, "fuzz_pipeline.json", fuzz::kNoDir);
  } catch (const pt::InputError&) {
    return 0;  // the validator refused the generated scene: fine, nothing to draw
  }
  try {
    fuzz::render_checked(scene);
  } catch (const pt::InputError&) {
    return 0;  // refused while drawing: a polygon too large to clip in double precision (E13)
  }
  return 0;
}
