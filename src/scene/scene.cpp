#include "scene/scene.h"

namespace pt {

const char* to_string(Shading s) {
  switch (s) {
    case Shading::None: return "none";
    case Shading::Flat: return "flat";
    case Shading::Gouraud: return "gouraud";
    case Shading::Phong: return "phong";
  }
  return "?";
}

const char* to_string(Interpolation i) {
  return i == Interpolation::Affine ? "affine" : "perspective";
}

const char* to_string(Sampling s) { return s == Sampling::Nearest ? "nearest" : "bilinear"; }

const char* to_string(Easing e) { return e == Easing::Linear ? "linear" : "smooth"; }

bool Scene::animated() const {
  if (!camera.animation.empty()) return true;
  for (const Object& o : objects)
    if (!o.animation.empty()) return true;
  return false;
}

const char* to_string(Arithmetic a) {
  switch (a) {
    case Arithmetic::Exact: return "exact";
    case Arithmetic::Float: return "float";
    case Arithmetic::Double: return "double";
  }
  return "?";
}

const char* to_string(DepthFormat f) {
  switch (f) {
    case DepthFormat::Float32: return "float32";
    case DepthFormat::Unorm16: return "unorm16";
    case DepthFormat::Unorm24: return "unorm24";
  }
  return "?";
}

bool Scene::lit(const Object& o) const { return o.shading != Shading::None && !lights.empty(); }

bool Scene::lit() const {
  for (const Object& o : objects)
    if (o.face_count() && lit(o)) return true;
  return false;
}

void Scene::override_knob(const std::string& section, const std::string& key,
                          const std::string& value) {
  if (section.empty()) {  // a top-level key such as "shading"
    defaults_applied.erase(key);
    overrides[key] = value;
    return;
  }
  if (defaults_applied.contains(section)) defaults_applied[section].erase(key);
  overrides[section + "." + key] = value;
}

void Scene::set_samples(int n) {
  const int side = n == 16 ? 4 : n == 4 ? 2 : 1;
  const long long w = (long long)image_width() * side, h = (long long)image_height() * side;
  if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels)
    throw InputError(std::to_string(n) + " samples per pixel make a " + std::to_string(w) + " x " +
                     std::to_string(h) + " sample grid, past the limit of " +
                     std::to_string(kMaxImageSide) + " per side and " +
                     std::to_string(kMaxImagePixels) +
                     " in all; use fewer samples or a smaller image");
  width = int(w), height = int(h), samples = n;
}

size_t Scene::polygon_count() const {
  size_t n = 0;
  for (const Object& o : objects) n += o.face_count();
  return n;
}

}  // namespace pt
