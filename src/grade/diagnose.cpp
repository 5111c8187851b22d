#include "grade/diagnose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace pt::grade {
namespace {

using Json = ojson;
using Vec = std::vector<double>;

// ---- Reading the values, as untrusted as the rest of the trace ----

const Json* field(const Json* j, const char* key) {
  if (!j || !j->is_object()) return nullptr;
  auto it = j->find(key);
  return it == j->end() ? nullptr : &*it;
}

std::optional<double> number(const Json* j) {
  if (!j || !j->is_number()) return std::nullopt;
  const double v = j->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// A numeric array of n entries (any n >= 1 when n is 0).
std::optional<Vec> vec(const Json* j, size_t n = 0) {
  if (!j || !j->is_array() || j->empty() || j->size() > 16 || (n && j->size() != n))
    return std::nullopt;
  Vec v;
  for (const Json& e : *j) {
    auto x = number(&e);
    if (!x) return std::nullopt;
    v.push_back(*x);
  }
  return v;
}

std::optional<bool> boolean(const Json* j) {
  return j && j->is_boolean() ? std::optional<bool>(j->get<bool>()) : std::nullopt;
}

double norm(const Vec& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// Equal but for rounding: the grader's own geometric tolerance (1e-9, absolute and relative).
// A rule says a value *is* something only when it is that to this precision.
bool near(double a, double b) { return std::fabs(a - b) <= 1e-9 * (1 + std::fabs(b)); }
bool near(const Vec& a, const Vec& b) {
  if (a.size() != b.size()) return false;
  const double scale = 1 + norm(b);
  for (size_t k = 0; k < a.size(); ++k)
    if (std::fabs(a[k] - b[k]) > 1e-9 * scale) return false;
  return true;
}
Vec scaled(Vec v, double s) {
  for (double& x : v) x *= s;
  return v;
}

std::string fmt(double v, int p = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", p, v);
  return buf;
}
std::string fmt(const Vec& v) {
  std::string s = "[";
  for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + fmt(v[k]);
  return s + "]";
}

// The last name in a path: "lights[0].L" -> "L", "clip[0]" -> "clip".
std::string leaf(const std::string& path) {
  const size_t dot = path.rfind('.');
  std::string s = dot == std::string::npos ? path : path.substr(dot + 1);
  return s.substr(0, s.find('['));
}

// ---- cull: E9 ----

bool turned_round(const Divergence& d) {
  auto e = vec(d.expected, 3), g = vec(d.got, 3);
  return e && g && norm(*e) > 0 && near(*g, scaled(*e, -1));
}

bool np_turned_round(const Divergence& d) { return d.path == "Np" && turned_round(d); }
std::string np_turned_round_says(const Divergence& d) {
  if (number(field(d.ref, "orientation")) == -1.0)
    return "Np is turned round: this polygon's object is mirrored or has \"front_face\": \"ccw\" (orientation -1), "
           "and E9 turns its Newell normal round so that its outside stays outside";
  return "Np is turned round: the winding is flipped (E9 sums (Pi - P0) x (Pi+1 - P0) over the corners in order; "
         "front faces run clockwise as the viewer sees them)";
}

bool np_normalised(const Divergence& d) {
  auto e = vec(d.expected, 3), g = vec(d.got, 3);
  return d.path == "Np" && e && g && std::fabs(norm(*e) - 1) > 1e-6 && norm(*e) > 0 &&
         near(*g, scaled(*e, 1 / norm(*e)));
}
std::string np_normalised_says(const Divergence& d) {
  return "Np is normalised: E9's Np is Newell's sum itself (|Np| = " +
         fmt(norm(*vec(d.expected, 3))) +
         ", twice the polygon's area); only its sign against V matters";
}

bool v_turned_round(const Divergence& d) { return d.path == "V" && turned_round(d); }
std::string v_turned_round_says(const Divergence&) {
  return "V is turned round: E9's V = E - P0 runs from the polygon to the eye (E at the origin, so V = -P0)";
}

bool verdict_all_inverted(const Divergence& d) {
  return d.path == "verdict" && d.polygons >= 2 && d.inverted == d.polygons;
}
std::string verdict_all_inverted_says(const Divergence& d) {
  return "every one of the " + std::to_string(d.polygons) +
         " polygons whose Np . V agrees got the opposite verdict: the test is turned round (E9: visible iff Np . V > 0)";
}

bool verdict_against_own(const Divergence& d) {
  auto nv = number(field(d.sub, "Np_dot_V"));
  const std::string v = d.got && d.got->is_string() ? d.got->get<std::string>() : "";
  return d.path == "verdict" && nv && ((v == "visible" && *nv <= 0) || (v == "culled" && *nv > 0));
}
std::string verdict_against_own_says(const Divergence& d) {
  const double nv = *number(field(d.sub, "Np_dot_V"));
  return "your own Np . V = " + fmt(nv) +
         (nv > 0 ? " is > 0, yet culled" : " is <= 0, yet visible") +
         ": E9's polygon is visible iff Np . V > 0";
}

// ---- clip: E10-E13 ----

bool divided_by_w(const Divergence& d) {
  auto e = vec(d.expected, 4), g = vec(d.got, 4);
  if (d.path.rfind("clip[", 0) != 0 || !e || !g || (*e)[3] == 0 || std::fabs((*e)[3] - 1) <= 1e-6)
    return false;
  return near(*g, scaled(*e, 1 / (*e)[3]));
}
std::string divided_by_w_says(const Divergence& d) {
  return "these are the clip coordinates divided by w = " + fmt((*vec(d.expected, 4))[3]) +
         ": E11-E13 clip E10's P times the eye-space point, before the division (E14)";
}

bool same_edge(const Divergence& d) {
  const Json *a = field(d.ref, "edge"), *b = field(d.sub, "edge");
  return a && b && *a == *b;
}

bool t_from_outside(const Divergence& d) {
  auto e = number(d.expected), g = number(d.got);
  return d.path == "t" && e && g && same_edge(d) && std::fabs(*e - 0.5) > 1e-6 && near(*g, 1 - *e);
}
std::string t_from_outside_says(const Divergence& d) {
  auto b0 = number(field(d.ref, "b0"));
  return "t = 1 - " + fmt(*number(d.expected)) +
         ": measured from the edge's outside end; E13's t = b0 / (b0 - b1) runs from the inside end" +
         (b0 ? ", where b0 = " + fmt(*b0) + " > 0" : "");
}

bool t_negated(const Divergence& d) {
  auto e = number(d.expected), g = number(d.got);
  return d.path == "t" && e && g && same_edge(d) && std::fabs(*e) > 1e-9 && near(*g, -*e);
}
std::string t_negated_says(const Divergence&) {
  return "t has the wrong sign: E13's t = b0 / (b0 - b1) lies between 0 and 1 on an edge that crosses (b0 > 0 > b1)";
}

// E13's ends of the crossing edge in the reference's polygon before this plane: P0 (inside), P1.
std::optional<std::pair<Vec, Vec>> edge_ends(const Divergence& d) {
  auto ends = vec(field(d.ref, "edge"), 2);
  if (!ends || !d.before || !d.before->is_array()) return std::nullopt;
  const double i0 = (*ends)[0], i1 = (*ends)[1];
  const double n = double(d.before->size());
  if (i0 < 0 || i1 < 0 || i0 >= n || i1 >= n || i0 != std::floor(i0) || i1 != std::floor(i1))
    return std::nullopt;
  auto p0 = vec(&(*d.before)[size_t(i0)], 4), p1 = vec(&(*d.before)[size_t(i1)], 4);
  if (!p0 || !p1) return std::nullopt;
  return std::make_pair(*p0, *p1);
}
Vec lerp(const Vec& a, const Vec& b, double t) {
  Vec v(a.size());
  for (size_t k = 0; k < a.size(); ++k) v[k] = a[k] + t * (b[k] - a[k]);
  return v;
}

bool vertex_not_with_t(const Divergence& d) {
  auto tr = number(field(d.ref, "t")), ts = number(field(d.sub, "t"));
  auto g = vec(d.got, 4);
  auto ends = edge_ends(d);
  if (d.path != "vertex" || !same_edge(d) || !tr || !ts || !near(*ts, *tr) || !g || !ends)
    return false;
  // Far from the submission's own P0 + t (P1 - P0), by more than its t's rounding could move it.
  const Vec own = lerp(ends->first, ends->second, *ts);
  Vec gap(4);
  for (int k = 0; k < 4; ++k) gap[k] = (*g)[k] - own[k];
  Vec edge(4);
  for (int k = 0; k < 4; ++k) edge[k] = ends->second[k] - ends->first[k];
  return norm(gap) > 1e-6 * (1 + norm(edge) + norm(own));
}
std::string vertex_not_with_t_says(const Divergence& d) {
  const double t = *number(field(d.sub, "t"));
  const auto [p0, p1] = *edge_ends(d);
  if (near(*vec(d.got, 4), lerp(p1, p0, t)))
    return "t agrees, yet the new vertex is P1 + t (P0 - P1), from the outside end: E13's vertex is P0 + t (P1 - P0), P0 the inside end";
  return "t agrees, yet the new vertex is not P0 + t (P1 - P0) = " + fmt(lerp(p0, p1, t)) +
         ": E13 interpolates the position (and every attribute) with the same t, from the inside end P0";
}

// ---- screen: E14, E15 ----

bool ndc_not_divided(const Divergence& d) {
  auto g = vec(d.got, 3), c = vec(field(d.ref, "clip"), 4);
  return d.path == "ndc" && g && c && std::fabs((*c)[3] - 1) > 1e-6 &&
         near(*g, Vec(c->begin(), c->begin() + 3));
}
std::string ndc_not_divided_says(const Divergence& d) {
  return "these are the clip coordinates' x, y, z as they are: E14 divides them by w = " +
         fmt((*vec(field(d.ref, "clip"), 4))[3]);
}

bool inv_w_is_w(const Divergence& d) {
  auto g = number(d.got);
  auto c = vec(field(d.ref, "clip"), 4);
  return d.path == "inv_w" && g && c && std::fabs(std::fabs((*c)[3]) - 1) > 1e-6 &&
         near(*g, (*c)[3]);
}
std::string inv_w_is_w_says(const Divergence& d) {
  const double w = (*vec(field(d.ref, "clip"), 4))[3];
  return "inv_w is w = " + fmt(w) + " itself: the divide (E14) multiplies by 1/w = " + fmt(1 / w);
}

bool y_not_flipped(const Divergence& d) {
  auto e = vec(d.expected), g = vec(d.got);
  if (d.path != "pixel" || !e || !g || e->size() != g->size() || e->size() < 2 || d.height <= 0)
    return false;
  const double H = d.height;
  return near((*g)[0], (*e)[0]) && near((*g)[1], H - (*e)[1]) && std::fabs((*e)[1] - H / 2) > 1e-6;
}
std::string y_not_flipped_says(const Divergence& d) {
  auto e = vec(d.expected), g = vec(d.got);
  return "py = " + fmt((*g)[1]) + " = " + std::to_string(d.height) + " - " + fmt((*e)[1]) +
         ": y is not flipped; E15's py = (1 - ys)/2 H puts the top of the view (ys = 1) on row 0";
}

// Each of px, py right, or scaled by the other side of the image (and one of them so).
bool sides_swapped(const Divergence& d) {
  auto e = vec(d.expected), g = vec(d.got);
  if (d.path != "pixel" || !e || !g || e->size() != g->size() || e->size() < 2 || d.width <= 0 ||
      d.height <= 0 || d.width == d.height)
    return false;
  const double r = double(d.height) / d.width;
  const bool xs = near((*g)[0], (*e)[0] * r) && !near((*e)[0] * r, (*e)[0]),
             ys = near((*g)[1], (*e)[1] / r) && !near((*e)[1] / r, (*e)[1]);
  return (xs || near((*g)[0], (*e)[0])) && (ys || near((*g)[1], (*e)[1])) && (xs || ys);
}
std::string sides_swapped_says(const Divergence& d) {
  auto e = vec(d.expected), g = vec(d.got);
  const bool x = !near((*g)[0], (*e)[0]);
  const std::string W = std::to_string(d.width), H = std::to_string(d.height);
  return x ? "px is scaled by the height H = " + H + ": E15 scales px by the width, W = " + W
           : "py is scaled by the width W = " + W + ": E15 scales py by the height, H = " + H;
}

// ---- raster: E16, E17 ----

// Where E17 puts a run of pixels that one trace has and the other has not, against xstart and
// xend: the reference's, or (where the reference has no span) the submission's own. "" when E17
// with those ends does not give the reference's answer for every pixel of the run: then
// something else is wrong, and nothing is said.
struct Ends {
  double xs, xe;
  bool own;  // the submission's xstart and xend
};
struct Run {
  int64_t a, b;
  bool extra;
};
struct Clause {
  std::string text;
  bool tie = false, outside = false;
};

std::optional<Ends> span_ends(const Divergence& d) {
  const Json* s = d.ref ? d.ref : d.sub;
  auto xs = number(field(s, "xstart")), xe = number(field(s, "xend"));
  if (!xs || !xe) return std::nullopt;
  return Ends{*xs, *xe, !d.ref};
}

// `has_span`: the submission has a span on this row (a whole span missing says no more than that,
// unless it is one pixel whose centre is on xstart).
std::optional<Clause> where_e17_puts(const Run& r, const Ends& e, int W, bool has_span) {
  const double ca = double(r.a) + 0.5, cb = double(r.b) + 0.5;
  const bool one = r.a == r.b;
  const std::string who = one ? "pixel " + std::to_string(r.a) + "'s centre " + fmt(ca, 17)
                              : "pixels " + std::to_string(r.a) + " to " + std::to_string(r.b) +
                                    " (centres " + fmt(ca, 17) + " to " + fmt(cb, 17) + ")";
  const std::string is = one ? " is " : " are ", your = e.own ? "your " : "";
  Clause c;
  if (r.extra && (r.b < 0 || r.a >= W)) {
    c.outside = true;
    c.text = who + is + "outside the image (columns 0 to " + std::to_string(W - 1) + ")";
  } else if (r.a < 0 || r.b >= W) {
    return std::nullopt;
  } else if (r.extra && ca >= e.xe) {
    c.tie = one && ca == e.xe;
    c.text =
        who + is +
        (c.tie ? "exactly on " + your + "xend" : "right of " + your + "xend = " + fmt(e.xe, 6));
  } else if (r.extra && cb < e.xs) {
    c.text = who + is + "left of " + your + "xstart = " + fmt(e.xs, 6);
  } else if (!r.extra && !e.own && ca >= e.xs && cb < e.xe && (has_span || (one && ca == e.xs))) {
    c.tie = one && ca == e.xs;
    c.text = who + is +
             (c.tie ? "exactly on xstart"
                    : "in [xstart, xend) = [" + fmt(e.xs, 6) + ", " + fmt(e.xe, 6) + ")");
  } else {
    return std::nullopt;
  }
  return c;
}

std::optional<std::vector<Clause>> coverage_clauses(const Divergence& d) {
  auto e = span_ends(d);
  if (d.check != "raster.coverage" || !e || d.width <= 0 || (d.missing.empty() && d.extra.empty()))
    return std::nullopt;
  std::vector<Run> runs;
  for (auto [a, b] : d.missing) runs.push_back({a, b, false});
  for (auto [a, b] : d.extra) runs.push_back({a, b, true});
  std::vector<Clause> out;
  for (const Run& r : runs) {
    auto c = where_e17_puts(r, *e, d.width, d.sub != nullptr);
    if (!c) return std::nullopt;
    out.push_back(*c);
  }
  return out;
}

bool against_e17(const Divergence& d) { return coverage_clauses(d).has_value(); }
std::string against_e17_says(const Divergence& d) {
  const std::vector<Clause> cs = *coverage_clauses(d);
  std::string s;
  bool tie = false, inside = false;
  for (const Clause& c : cs)
    s += (s.empty() ? "" : "; ") + c.text, tie |= c.tie, inside |= !c.outside;
  if (inside) s += ": E17 holds pixel i iff xstart <= i + 1/2 < xend";
  if (tie) s += " (the top-left rule: a centre on the left edge is in, one on the right edge out)";
  if (!inside) s += ": a span holds only the image's pixels";
  return s;
}

// E16 at the top (or bottom) of the pixel row instead of the scanline through its centres.
std::optional<double> x_off_centre(const Divergence& d) {
  const int k = d.path == "xstart" ? 0 : d.path == "xend" ? 1 : -1;
  const Json* edges = field(d.ref, "edges");
  auto j = number(field(d.ref, "scanline"));
  auto g = number(d.got);
  if (k < 0 || !edges || !edges->is_array() || edges->size() != 2 || !j || !g) return std::nullopt;
  auto from = vec(field(&(*edges)[size_t(k)], "from"), 2),
       to = vec(field(&(*edges)[size_t(k)], "to"), 2);
  if (!from || !to || (*to)[1] == (*from)[1]) return std::nullopt;
  auto x = [&](double y) {
    return (*from)[0] + (y - (*from)[1]) * ((*to)[0] - (*from)[0]) / ((*to)[1] - (*from)[1]);
  };
  for (double y : {*j, *j + 1})
    if (near(*g, x(y)) && !near(x(y), x(*j + 0.5))) return y;
  return std::nullopt;
}
bool x_off_centre_holds(const Divergence& d) { return x_off_centre(d).has_value(); }
std::string x_off_centre_says(const Divergence& d) {
  const double y = *x_off_centre(d), j = *number(field(d.ref, "scanline"));
  return d.path + " is the " + (d.path == "xstart" ? "left" : "right") +
         " edge's x at y = " + fmt(y, 17) + ", the pixel row's " + (y == j ? "top" : "bottom") +
         ": E16 takes x on the scanline through the pixel centres, y = j + 1/2 = " +
         fmt(j + 0.5, 17);
}

// ---- depth: E18, E19 ----

// The value a z-buffer of `format` holds for z (as the reference's depth stage stores it).
std::optional<double> quantize(double z, const std::string& format) {
  if (format == "float32") return double(float(z));
  const double levels = format == "unorm16" ? 65535.0 : format == "unorm24" ? 16777215.0 : 0;
  if (levels == 0) return std::nullopt;
  return double(float(std::nearbyint(std::clamp(z, 0.0, 1.0) * levels) / levels));
}

struct SpanZ {
  double xa, xb, za, zb, i;
};
std::optional<SpanZ> span_z(const Divergence& d) {
  auto xa = number(field(d.span, "xstart")), xb = number(field(d.span, "xend"));
  auto z = vec(field(d.span, "z"), 2);
  auto px = vec(field(d.ref, "pixel"), 2);
  if (d.path != "z" || !xa || !xb || !z || !px || *xb == *xa) return std::nullopt;
  return SpanZ{*xa, *xb, (*z)[0], (*z)[1], (*px)[0]};
}
double clamp_to_ends(double z, const SpanZ& s) {
  return std::clamp(z, std::min(s.za, s.zb), std::max(s.za, s.zb));
}

// got is `value` as the buffer stores it, and expected is clearly not. A value at either end of
// the span is left out: a submission that gives every pixel za (the depth starter) would
// otherwise match any formula whose clamp lands on za.
bool is_stored(const Divergence& d, const SpanZ& s, double value) {
  auto e = number(d.expected), g = number(d.got);
  auto q = quantize(value, d.depth_format);
  auto qa = quantize(s.za, d.depth_format), qb = quantize(s.zb, d.depth_format);
  return e && g && q && std::fabs(*g - *q) <= 2e-7 && std::fabs(*e - *q) > 1e-6 &&
         std::fabs(*q - *qa) > 1e-6 && std::fabs(*q - *qb) > 1e-6;
}

// E26's weighting applied to zs: 1/ze at the ends, by E14 backwards, is proportional to 1 - zs (F -
// D)/F.
std::optional<double> perspective_z(const Divergence& d) {
  auto s = span_z(d);
  if (!s || !(d.far_ratio > 0)) return std::nullopt;
  const double ia = 1 - s->za * d.far_ratio, ib = 1 - s->zb * d.far_ratio;
  if (!(ia > 0) || !(ib > 0)) return std::nullopt;
  const double t = (s->i + 0.5 - s->xa) / (s->xb - s->xa);
  return clamp_to_ends(((1 - t) * s->za * ia + t * s->zb * ib) / ((1 - t) * ia + t * ib), *s);
}
bool depth_perspective(const Divergence& d) {
  auto z = perspective_z(d);
  return z && is_stored(d, *span_z(d), *z);
}
std::string depth_perspective_says(const Divergence&) {
  return "this is the span's ends weighted by 1/ze, as E26 weights colours: zs is linear in screen space already (E18), "
         "so it is interpolated linearly";
}

bool depth_at_left_edge(const Divergence& d) {
  auto s = span_z(d);
  return s &&
         is_stored(d, *s,
                   clamp_to_ends(s->za + (s->i - s->xa) / (s->xb - s->xa) * (s->zb - s->za), *s));
}
std::string depth_at_left_edge_says(const Divergence& d) {
  const double i = span_z(d)->i;
  return "this is E18 at x = " + fmt(i, 17) +
         ", the pixel's left edge: a fragment's depth is taken at its centre, i + 1/2 = " +
         fmt(i + 0.5, 17);
}

// z is the span's depth at xstart at a pixel whose centre is clearly past it.
bool depth_is_za(const Divergence& d) {
  auto s = span_z(d);
  auto e = number(d.expected), g = number(d.got);
  auto qa = s ? quantize(s->za, d.depth_format) : std::nullopt;
  return s && e && g && qa && *g == *qa && std::fabs(*e - *qa) > 1e-6 && s->i + 0.5 > s->xa &&
         s->za != s->zb;
}
std::string depth_is_za_says(const Divergence&) {
  return "this is za, the span's depth at xstart: E18 interpolates between za at xstart and zb at xend, at the pixel's centre";
}

bool cleared_not_far(const Divergence& d) {
  auto e = number(d.expected), g = number(d.got);
  return d.path == "Z_before" && e == 1.0 && g && *g != 1.0;
}
std::string cleared_not_far_says(const Divergence& d) {
  return "nothing was kept at this pixel yet (the reference's Z is 1): E19 clears the z-buffer to 1, the far plane, not " +
         fmt(*number(d.got));
}

// The submission's own z and Z at a fragment whose kept differs, where E19 was applied.
std::optional<std::pair<double, double>> own_z(const Divergence& d) {
  auto z = number(field(d.sub, "z")), Z = number(field(d.sub, "Z_before"));
  if (d.path != "kept" || !d.depth_test || !z || !Z || !boolean(d.got) || !boolean(d.expected))
    return std::nullopt;
  return std::make_pair(*z, *Z);
}
bool tie_kept(const Divergence& d) {
  auto z = own_z(d);
  return z && z->first == z->second && *boolean(d.got);
}
std::string tie_kept_says(const Divergence&) {
  return "z = Z: on a tie E19 keeps the fragment already there (kept iff z < Z, strictly; z <= Z lets the later polygon win)";
}
bool farther_kept(const Divergence& d) {
  auto z = own_z(d);
  return z && z->first > z->second && *boolean(d.got);
}
std::string farther_kept_says(const Divergence& d) {
  auto z = own_z(d);
  return "your z = " + fmt(z->first, 9) + " is farther than your Z = " + fmt(z->second, 9) +
         " (zs grows away from the eye, E14): E19 keeps only a nearer fragment, z < Z";
}
bool nearer_rejected(const Divergence& d) {
  auto z = own_z(d);
  return z && z->first < z->second && !*boolean(d.got);
}
std::string nearer_rejected_says(const Divergence& d) {
  auto z = own_z(d);
  return "your z = " + fmt(z->first, 9) + " is nearer than your Z = " + fmt(z->second, 9) +
         ": E19 keeps it (kept iff z < Z)";
}

// ---- shade: E22, E24, E25 ----

// E24's vectors N, L, V and R are unit vectors; the reference's is, the submission's is not.
bool not_unit(const Divergence& d) {
  const std::string v = leaf(d.path);
  auto e = vec(d.expected, 3), g = vec(d.got, 3);
  return (v == "N" || v == "L" || v == "V" || v == "R") && d.path.rfind("values.", 0) != 0 && e &&
         g && std::fabs(norm(*e) - 1) <= 1e-9 && std::fabs(norm(*g) - 1) > 1e-6;
}
std::string not_unit_says(const Divergence& d) {
  const std::string v = leaf(d.path);
  const Vec e = *vec(d.expected, 3), g = *vec(d.got, 3);
  const std::string len = "|" + v + "| = " + fmt(norm(g), 3);
  if (d.path == "reflection.N") return len + ": E22 normalises the interpolated normal before E24";
  const bool along = norm(g) > 0 && near(g, scaled(e, norm(g)));
  return len + (along ? ": " + v + " is not normalised; E24 takes unit vectors"
                      : ": E24 takes unit vectors");
}

bool shade_turned_round(const Divergence& d) {
  const std::string v = leaf(d.path);
  return (v == "L" || v == "V" || v == "R" || v == "N") && turned_round(d);
}
std::string shade_turned_round_says(const Divergence& d) {
  const std::string v = leaf(d.path);
  if (v == "L")
    return "L is turned round: E24's L is the unit vector from the surface point towards the light (light position - P, or -(light direction))";
  if (v == "V")
    return "V is turned round: E24's V is the unit vector from the surface point towards the eye (eye - P)";
  if (v == "R") return "R is turned round: E24's R = 2 (N.L) N - L, the mirror of L about N";
  return "N is turned round: E24's N is the surface's outward unit normal";
}

bool diffuse_negative(const Divergence& d) {
  auto e = vec(d.expected), g = vec(d.got);
  if (leaf(d.path) != "kd_Ii_max0_NL" || !e || !g) return false;
  return std::all_of(e->begin(), e->end(), [](double x) { return x >= 0; }) &&
         std::any_of(g->begin(), g->end(), [](double x) { return x < -1e-12; });
}
std::string diffuse_negative_says(const Divergence&) {
  return "the diffuse term is negative: E24 takes max(0, N.L), so a light behind the surface adds nothing";
}

// The light entry the path is in: "reflection.lights[1].specular" -> that light of d.ref.
const Json* light_of(const Divergence& d) {
  const size_t open = d.path.rfind("lights[");
  if (open == std::string::npos) return nullptr;
  const Json* root = d.path.rfind("reflection.", 0) == 0 ? field(d.ref, "reflection") : d.ref;
  const Json* lights = field(root, "lights");
  const size_t k = size_t(std::atoi(d.path.c_str() + open + 7));
  return lights && lights->is_array() && k < lights->size() ? &(*lights)[k] : nullptr;
}
bool specular_behind(const Divergence& d) {
  auto e = vec(d.expected), g = vec(d.got);
  auto nl = number(field(light_of(d), "N_dot_L"));
  if (leaf(d.path) != "specular" || !e || !g || !nl || *nl > 0) return false;
  return std::all_of(e->begin(), e->end(), [](double x) { return x == 0; }) &&
         std::any_of(g->begin(), g->end(), [](double x) { return x != 0; });
}
std::string specular_behind_says(const Divergence& d) {
  return "this light is behind the surface (N.L = " + fmt(*number(field(light_of(d), "N_dot_L"))) +
         " <= 0): E24's specular term is 0 there";
}

const std::vector<DiagnosisRule> kRules = {
    {"cull.normal", "cull.Np-turned-round", np_turned_round, np_turned_round_says},
    {"cull.normal", "cull.Np-normalised", np_normalised, np_normalised_says},
    {"cull.normal", "cull.V-turned-round", v_turned_round, v_turned_round_says},
    {"cull.verdict", "cull.verdict-all-inverted", verdict_all_inverted, verdict_all_inverted_says},
    {"cull.verdict", "cull.verdict-against-own-Np.V", verdict_against_own,
     verdict_against_own_says},
    {"clip.project", "clip.divided-by-w", divided_by_w, divided_by_w_says},
    {"clip.crossings", "clip.t-from-outside-end", t_from_outside, t_from_outside_says},
    {"clip.crossings", "clip.t-negated", t_negated, t_negated_says},
    {"clip.crossings", "clip.vertex-not-with-t", vertex_not_with_t, vertex_not_with_t_says},
    {"screen.divide", "screen.ndc-not-divided", ndc_not_divided, ndc_not_divided_says},
    {"screen.divide", "screen.inv_w-is-w", inv_w_is_w, inv_w_is_w_says},
    {"screen.viewport", "screen.y-not-flipped", y_not_flipped, y_not_flipped_says},
    {"screen.viewport", "screen.width-height-swapped", sides_swapped, sides_swapped_says},
    {"raster.coverage", "raster.against-E17", against_e17, against_e17_says},
    {"raster.edges", "raster.x-off-the-centres", x_off_centre_holds, x_off_centre_says},
    {"depth.z", "depth.perspective-correct", depth_perspective, depth_perspective_says},
    {"depth.z", "depth.at-the-left-edge", depth_at_left_edge, depth_at_left_edge_says},
    {"depth.z", "depth.za-everywhere", depth_is_za, depth_is_za_says},
    {"depth.test", "depth.cleared-not-to-far", cleared_not_far, cleared_not_far_says},
    {"depth.test", "depth.tie-kept", tie_kept, tie_kept_says},
    {"depth.test", "depth.farther-kept", farther_kept, farther_kept_says},
    {"depth.test", "depth.nearer-rejected", nearer_rejected, nearer_rejected_says},
    {"shade.terms", "shade.not-unit", not_unit, not_unit_says},
    {"shade.terms", "shade.vector-turned-round", shade_turned_round, shade_turned_round_says},
    {"shade.terms", "shade.diffuse-negative", diffuse_negative, diffuse_negative_says},
    {"shade.terms", "shade.specular-behind", specular_behind, specular_behind_says},
};

}  // namespace

const std::vector<DiagnosisRule>& diagnosis_rules() { return kRules; }

Diagnosis diagnose(const Divergence& d) {
  for (const DiagnosisRule& r : kRules)
    if (d.check == r.check && r.holds(d)) return {r.name, r.says(d)};
  return {};
}

std::string with_diagnosis(const std::string& message, const Divergence& d) {
  const Diagnosis g = diagnose(d);
  return g.rule.empty() ? message : message + " \u2014 " + g.text;
}

}  // namespace pt::grade
