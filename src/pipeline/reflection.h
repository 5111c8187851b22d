// The Phong local reflection model (E24): used per polygon (flat, E25), per vertex (Gouraud,
// E20) and per pixel (Phong, E22). Not a stage: a formula stages share. Its own file because it
// is the shade assignment's graded work: the student kit for shade hides reflect().
#pragma once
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

// E24 at world point P with unit normal N, seen from the eye E. When `terms` is given, it gets
// every vector and term, each with where it came from, so a learner can redo the sum.
Reflection reflect(const Scene& scene, const Material& m, const dvec3& P, const dvec3& N, const dvec3& E,
                   ojson* terms = nullptr);

}  // namespace pt
