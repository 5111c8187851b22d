// E24's terms as the trace shows them, for the world stage (Gouraud, at the vertices) and the
// shade stage (flat at the centroid, Phong at the pixel).
#include "records/records.h"

namespace pt {

ojson reflection_json(const ReflectionTerms& t) {
  ojson lights = ojson::array();
  for (const LightTerms& l : t.lights)
    lights.push_back({{"type", l.point ? "point" : "directional"},
                      {"Ii", arr(l.Ii)},
                      {"L", arr(l.L)},
                      {"L_from", l.point ? "light position - P, normalised" : "-(light direction)"},
                      {"N_dot_L", l.N_dot_L},
                      {"R", arr(l.R)},
                      {"R_from", "2 (N.L) N - L"},
                      {"R_dot_V", l.R_dot_V},
                      {"kd_Ii_max0_NL", arr(l.diffuse)},
                      {"specular", arr(l.specular)}});
  return {{"P", arr(t.P)},
          {"N", arr(t.N)},
          {"V", arr(t.V)},
          {"V_from", "eye - P, normalised"},
          {"material", {{"ka", t.ka}, {"kd", t.kd}, {"ks", t.ks}, {"n", t.n}}},
          {"I_amb", arr(t.I_amb)},
          {"ka_I_amb", arr(t.ka_I_amb)},
          {"lights", lights},
          {"A", arr(t.A)},
          {"S", arr(t.S)},
          {"I_is", "C * A + S (E24)"}};
}

}  // namespace pt
