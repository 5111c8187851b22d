// The Phong local reflection model (E24) and texture lookup: used per polygon (flat, E25),
// per vertex (Gouraud, E20) and per pixel (Phong, E22). Not a stage: a formula stages share.
#pragma once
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

// The texel colour at (u, v): nearest takes the texel whose square holds the point; bilinear
// weighs the four texels whose centres surround it. The image repeats outside [0, 1].
dvec3 sample(const Texture& t, dvec2 uv);

// The colour C that E24 multiplies: the texture's at uv, else the material's.
inline dvec3 surface_colour(const Material& m, dvec2 uv) { return m.texture ? sample(*m.texture, uv) : m.colour; }

}  // namespace pt
