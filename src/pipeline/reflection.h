// The Phong local reflection model (E24): used per polygon (flat, E25), per vertex (Gouraud,
// E20) and per pixel (Phong, E22). Not a stage: a formula stages share. Its own file because it
// is the shade assignment's graded work: the student kit for shade hides reflect().
#pragma once
#include <vector>

#include "pipeline/texture.h"
#include "scene/scene.h"

namespace pt {

// E24 split by what multiplies the surface colour C:
//   I = C * A + S,   A = ka I_amb + Σ Ii kd max(0, N.L),   S = Σ Ii ks max(0, R.V)^n
// so a texture can supply C per pixel after A and S were interpolated (textured Gouraud).
struct Reflection {
  dvec3 A{0.0}, S{0.0};
  dvec3 I(const dvec3& C) const { return C * A + S; }
};

// E24's terms for one light that is not ambient, as they were summed.
struct LightTerms {
  bool point;   // a point light (else directional)
  dvec3 Ii, L;  // its intensity, and the unit vector towards it
  double N_dot_L;
  dvec3 R;  // 2 (N.L) N - L
  double R_dot_V;
  dvec3 diffuse;   // Ii kd max(0, N.L)
  dvec3 specular;  // Ii ks max(0, R.V)^n, 0 where N.L <= 0
};
// Every vector and term of E24 at one point, so that a learner can redo the sum.
struct ReflectionTerms {
  dvec3 P{0.0}, N{0.0}, V{0.0};
  double ka = 0, kd = 0, ks = 0, n = 0;  // the material's
  dvec3 I_amb{0.0}, ka_I_amb{0.0};       // the ambient lights' sum, and ka times it
  std::vector<LightTerms> lights;
  dvec3 A{0.0}, S{0.0};
};

// E24 at world point P with unit normal N, seen from the eye E. When `terms` is given, it gets
// every vector and term (a traced run's witness).
Reflection reflect(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N,
                   const dvec3& E, ReflectionTerms* terms = nullptr);

}  // namespace pt
