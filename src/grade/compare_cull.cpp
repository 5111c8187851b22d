// The grader's comparison of the cull stage (E9): its checks, record by record.
#include "grade/comparer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "base/boundaries.h"
#include "grade/diagnose.h"

namespace pt::grade {

void Comparer::cull() {
  const Json *R, *S;
  if (!load(Stage::Cull, R, S)) return;
  const Index sub = by_polygon(*S);
  const PassedOn clip = passed_on(Stage::Clip);
  // (agreeing, inverted): a pair, not a structured binding, which clang 14 cannot capture below.
  const std::pair<size_t, size_t> verdicts = inverted_verdicts(*R, sub);
  each_polygon(
      Stage::Cull, *R, sub, "cull.verdict", false,
      [&](int64_t p, const Json& r, const Json& s, const std::string& at) {
        bool good = true;
        Diff d;
        if (differ_in(r, s, {"P0", "Np", "V", "Np_dot_V", "orientation"}, geom_tol, d))
          fail("cull.normal",
               with_diagnosis(at + ": " + d.text(), divergence("cull.normal", d, &r, &s))),
              good = false;
        else
          ok("cull.normal");
        const std::string rv = as_str(field(&r, "verdict")), sv = as_str(field(&s, "verdict"));
        if (rv != sv) {
          if (edge_on(r)) {
            res_.notes.push_back(
                at + " is edge-on (Np . V = " + num(field(&r, "Np_dot_V")->get<double>()) +
                "): either verdict is accepted, and it is left out of later stages");
            ok("cull.verdict");
            bad_.insert(p);
            return;
          }
          const double nv = field(&r, "Np_dot_V") && field(&r, "Np_dot_V")->is_number()
                                ? field(&r, "Np_dot_V")->get<double>()
                                : 0;
          Divergence v = divergence(
              "cull.verdict", {"verdict", field(&r, "verdict"), field(&s, "verdict")}, &r, &s);
          v.polygons = verdicts.first, v.inverted = verdicts.second;
          fail("cull.verdict", with_diagnosis(at + ": expected verdict " + rv + " (Np . V = " +
                                                  num(nv) + (nv > 0 ? " > 0" : " <= 0") +
                                                  "), got " + (sv.empty() ? "none" : sv),
                                              v));
          good = false;
        } else if (clip.both && (clip.ref.count(p) != 0) != (clip.sub.count(p) != 0)) {
          fail("cull.verdict", at + ": the verdict is " + rv + ", yet the polygon " +
                                   (clip.sub.count(p) ? "was" : "was not") +
                                   " passed on to clip (04-clip.json)");
          good = false;
        } else {
          ok("cull.verdict");
        }
        if (!good) bad_.insert(p);
      },
      [&](int64_t p, const Json&) { bad_.insert(p); });
}

// For cull.verdict's diagnosis: the polygons whose Np . V agrees (and is not edge-on), and how
// many of them got the opposite verdict.
std::pair<size_t, size_t> Comparer::inverted_verdicts(const Json& R, const Index& sub) {
  size_t n = 0, inverted = 0;
  for (const Json& r : R) {
    const auto p = as_int(field(&r, "polygon"));
    const auto it = p ? sub.find(*p) : sub.end();
    Diff d;
    if (it == sub.end() || edge_on(r) || differ_in(r, *it->second, {"Np_dot_V"}, geom_tol, d))
      continue;
    const std::string rv = as_str(field(&r, "verdict")), sv = as_str(field(it->second, "verdict"));
    if ((rv != "visible" && rv != "culled") || (sv != "visible" && sv != "culled")) continue;
    ++n, inverted += rv != sv;
  }
  return {n, inverted};
}

bool Comparer::edge_on(const Json& r) {
  const Json *np = field(&r, "Np"), *v = field(&r, "V"), *d = field(&r, "Np_dot_V");
  if (!np || !v || !d || !d->is_number() || !numeric_array(*np) || !numeric_array(*v)) return false;
  double ln = 0, lv = 0;
  for (const Json& x : *np) ln += x.get<double>() * x.get<double>();
  for (const Json& x : *v) lv += x.get<double>() * x.get<double>();
  return std::fabs(d->get<double>()) <= 1e-9 * std::sqrt(ln * lv);
}

}  // namespace pt::grade
