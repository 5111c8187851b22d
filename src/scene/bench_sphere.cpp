#include "scene/bench_sphere.h"

#include "scene/sphere.h"
#include "scene/transforms.h"

namespace pt {

Scene bench_sphere_scene(int frequency, bool cull, int size) {
  Scene s;
  s.file = "icosphere (bench --scaling)";
  s.width = s.height = size;
  s.background = {0.05, 0.05, 0.08};
  s.camera.eye = {0, 0, 0}, s.camera.target = {0, 0, 1}, s.camera.up = {0, 1, 0};
  s.camera.D = 1, s.camera.F = 10, s.camera.h = 0.5;
  s.shading = Shading::Gouraud;
  s.lights = {{Light::Ambient, {0.15, 0.15, 0.15}}, {Light::Point, {1, 1, 1}, {-3, 4, -2}}};
  Object o;
  o.name = "icosphere", o.path = "bench --scaling";
  o.transform = {{"translate", ojson::array({0, 0, 3}), translation({0, 0, 3})}};
  o.local = o.still = o.transform[0].matrix;
  o.material.colour = {0.9, 0.45, 0.2};
  o.material.ka = 1, o.material.kd = 0.8, o.material.ks = 0.4, o.material.n = 20;
  o.shading = Shading::Gouraud;
  o.cull = cull;
  // with the sphere's exact normals, carried by the normal matrix (E7)
  set_mesh(o, icosphere(1.0, frequency));
  s.objects.push_back(std::move(o));
  return s;
}

}  // namespace pt
