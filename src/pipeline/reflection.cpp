#include "pipeline/reflection.h"

#include <algorithm>
#include <cmath>

#include "scene/transforms.h"

namespace pt {

Reflection reflect(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N,
                   const dvec3& E, ReflectionTerms* terms) {
  // A surface point at the eye (an edge-on polygon) or at a light has no direction to it:
  // take the normal, rather than normalising a zero vector into NaN. Otherwise v * 1/sqrt(v.v),
  // glm::normalize's own arithmetic, with the square root taken once for the test and the division.
  auto unit = [&](const dvec3& v) {
    const double length = std::sqrt(glm::dot(v, v));
    return length > 0 ? v * (1.0 / length) : N;
  };
  const dvec3 V = unit(E - P);
  dvec3 ambient(0.0);
  for (const Light& l : scene.lights)
    if (l.type == Light::Ambient) ambient += l.intensity;
  Reflection r;
  r.A = m.ka * ambient;
  // the lights' terms as they are summed
  if (terms) *terms = {P, N, V, m.ka, m.kd, m.ks, m.n, ambient, r.A, {}, {}, {}};
  for (const Light& l : scene.lights) {
    if (l.type == Light::Ambient) continue;
    const dvec3 L = l.type == Light::Point ? unit(l.position - P) : -l.direction;
    const double NL = glm::dot(N, L);
    const dvec3 R = 2.0 * NL * N - L;
    const double RV = glm::dot(R, V);
    const dvec3 diffuse = l.intensity * m.kd * std::max(0.0, NL);
    // The specular term is 0 where the light is behind the surface (N.L <= 0), and where
    // R.V <= 0 (pow(0, 0) would otherwise be 1 for n = 0).
    const dvec3 specular = NL > 0 && RV > 0 ? l.intensity * m.ks * std::pow(RV, m.n) : dvec3(0.0);
    r.A += diffuse, r.S += specular;
    if (terms)
      terms->lights.push_back(
          {l.type == Light::Point, l.intensity, L, NL, R, RV, diffuse, specular});
  }
  if (terms) terms->A = r.A, terms->S = r.S;
  return r;
}

}  // namespace pt
