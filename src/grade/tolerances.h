// The grader's tolerances: how far a submission's number may lie from the reference's and still
// be the same, by kind of value (lessons/assignments/README.md lists them), and which keys are
// prose the grader never compares. A course config may override them (tolerances_in_force).
#pragma once
#include <set>
#include <string>
#include <vector>

#include "grade/compare.h"

namespace pt::grade {

constexpr Tolerance kGeom{1e-9, 1e-9};
constexpr Tolerance kDepth32{1e-6, 0};
constexpr Tolerance kColour{1e-6, 0};
constexpr Tolerance kExact{0, 0};
constexpr double kPngLevels = 1;  // 8-bit levels

inline const std::vector<NamedTolerance> kTolerances = {
    {"geometry",
     "positions, normals, clip coordinates, boundary values, b0, b1, t, NDC, 1/w, pixel coordinates, xstart, xend, depth at span ends, attributes, E24's vectors and dot products",
     kGeom,
     "rounding only: two correct programs differ by about 1e-15 relative; any real mistake moves them far more"},
    {"depth", "fragment depths z and Z (07-depth.json, depth.exr)", kDepth32,
     "the z-buffer holds 32-bit floats (one step is 6e-8 near 1); 1e-6 allows a different order of operations"},
    {"colour", "colours and E24's terms (A, S, I, C, diffuse, specular)", kColour,
     "linear colours, before rounding to 8 bits"},
    {"png", "colour.png, in 8-bit levels (0 to 255)", Tolerance{kPngLevels, 0},
     "one level: a colour on a rounding boundary may round either way"},
    {"exact",
     "pixels, scanlines, snapped vertices (1/256 pixel), vertex ids, counts, verdicts, kept",
     kExact, "decided in integers or words: they must be the same"},
};

// The tolerances in force while compare_traces runs: kTolerances' values, with a course's
// overrides in place (by key), indexed as kTolerances is.
enum ToleranceId : size_t { kGeomId, kDepthId, kColourId, kPngId };
inline thread_local std::vector<Tolerance> t_in_force;
inline Tolerance in_force(ToleranceId id) {
  return t_in_force.empty() ? kTolerances[id].tol : t_in_force[id];
}
struct InForce {
  explicit InForce(const ToleranceOverrides& o) {
    t_in_force.clear();
    for (const NamedTolerance& t : tolerances_in_force(o)) t_in_force.push_back(t.tol);
  }
  ~InForce() { t_in_force.clear(); }
};

// Prose the trace carries for people: never graded.
inline const std::set<std::string> kProse = {"why",  "V_from",      "L_from",   "R_from",  "N_from",
                                             "I_is", "along_edges", "pictures", "material"};

inline Tolerance shade_tol(const std::string& key) {
  static const std::set<std::string> colours = {
      "colour",        "I",        "A",        "S",     "C", "texel",
      "kd_Ii_max0_NL", "specular", "ka_I_amb", "I_amb", "Ii"};
  static const std::set<std::string> exact = {"polygon", "object", "pixel"};
  if (colours.count(key)) return in_force(kColourId);
  if (exact.count(key)) return kExact;
  return in_force(kGeomId);
}
inline Tolerance geom_tol(const std::string& key) {
  static const std::set<std::string> exact = {
      "polygon", "object",   "face",      "vertices", "edge",     "snapped",     "area2", "first",
      "last",    "scanline", "fragments", "kept",     "rejected", "orientation", "x_num", "x_den"};
  return exact.count(key) ? kExact : in_force(kGeomId);
}
inline Tolerance depth_tol(const std::string& key) {
  return key == "z" || key == "Z_before" ? in_force(kDepthId) : kExact;
}
using TolFn = Tolerance (*)(const std::string&);

}  // namespace pt::grade
