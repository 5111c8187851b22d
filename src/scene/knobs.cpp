#include "scene/knobs.h"

#include <algorithm>

#include "scene/surfaces.h"

namespace pt {
namespace {

template <class E>
E pick(const std::string& knob, const std::string& value, std::initializer_list<E> options) {
  if (auto e = from_string(value, options)) return *e;
  std::string list;
  for (E e : options) list += std::string(list.empty() ? "" : ", ") + to_string(e);
  throw InputError("--" + knob + ": \"" + value + "\" is not one of " + list);
}

int whole(const std::string& knob, const std::string& value) {
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(value, &used);
  } catch (...) {
    used = 0;
  }
  if (value.empty() || used != value.size())
    throw InputError("--" + knob + ": \"" + value + "\" is not a whole number");
  return v;
}

}  // namespace

const std::vector<std::string>& knob_names() {
  static const std::vector<std::string> names = {"shading", "interpolation", "arithmetic",
                                                 "samples", "tessellation",  "depth"};
  return names;
}

std::vector<std::string> knob_values(const std::string& knob) {
  if (knob == "shading") return {"flat", "gouraud", "phong"};
  if (knob == "interpolation") return {"affine", "perspective"};
  if (knob == "arithmetic") return {"float", "double", "exact"};
  if (knob == "samples") return {"1", "4", "16"};
  if (knob == "tessellation") return {"2", "4", "8", "16", "32"};
  if (knob == "depth") return {"unorm16", "unorm24", "float32"};
  return {};
}

std::string knob_value(const Scene& scene, const std::string& knob) {
  if (knob == "shading") {
    for (const Object& o : scene.objects)
      if (o.face_count() && o.shading != scene.objects.front().shading) return "mixed";
    return to_string(scene.objects.empty() ? scene.shading : scene.objects.front().shading);
  }
  if (knob == "interpolation") return to_string(scene.interpolation);
  if (knob == "arithmetic") return to_string(scene.arithmetic);
  if (knob == "samples") return std::to_string(scene.samples);
  if (knob == "depth") return to_string(scene.depth_format);
  if (knob == "tessellation") {
    for (const Object& o : scene.objects)
      if (o.surface) return std::to_string(o.surface->tessellation);
    return "none";
  }
  return "";
}

void set_knob(Scene& scene, const std::string& knob, const std::string& value) {
  if (knob == "shading") {
    scene.shading =
        pick(knob, value, {Shading::None, Shading::Flat, Shading::Gouraud, Shading::Phong});
    for (Object& o : scene.objects) o.shading = scene.shading;
    scene.override_knob("", "shading", value + " (every object)");
  } else if (knob == "interpolation") {
    scene.interpolation = pick(knob, value, {Interpolation::Affine, Interpolation::Perspective});
    scene.override_knob("", "interpolation", value);
  } else if (knob == "arithmetic") {
    scene.arithmetic =
        pick(knob, value, {Arithmetic::Exact, Arithmetic::Float, Arithmetic::Double});
    scene.override_knob("raster", "arithmetic", value);
  } else if (knob == "depth") {
    scene.depth_format =
        pick(knob, value, {DepthFormat::Float32, DepthFormat::Unorm16, DepthFormat::Unorm24});
    scene.override_knob("depth", "format", value);
  } else if (knob == "samples") {
    const int n = whole(knob, value);
    if (n != 1 && n != 4 && n != 16)
      throw InputError("--samples: expected 1, 4 or 16 samples per pixel; found " + value);
    try {
      scene.set_samples(n);
    } catch (const InputError& e) {
      throw InputError(std::string("--samples: ") + e.what());
    }
    scene.override_knob("raster", "samples", value);
  } else if (knob == "tessellation") {
    set_tessellation(scene, whole(knob, value));  // writes its own overrides, one per surface
  } else {
    throw InputError("unknown knob \"" + knob + "\"");
  }
}

}  // namespace pt
