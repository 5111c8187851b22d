// The grader's diagnoses (issue 16, src/grade/diagnose.h): for each rule, hand-made reference and
// submission values that make it speak, with the numbers of its sentence worked out by hand,
// and near misses that must get no diagnosis (or not that one): a diagnosis must never be wrong.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "grade/compare.h"
#include "grade/diagnose.h"

using namespace pt::grade;
using oj = nlohmann::ordered_json;

namespace {

// A divergence of `check` at `path`: expected e, got g, in the records r and s.
struct Case {
  oj e, g, r = oj::object(), s = oj::object();
  Divergence d;
  Case(const char* check, const char* path, oj expected, oj got)
      : e(std::move(expected)), g(std::move(got)) {
    d.check = check, d.path = path;
  }
  Diagnosis run() {
    d.expected = &e, d.got = &g, d.ref = &r, d.sub = &s;
    return diagnose(d);
  }
};

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("diagnose: every rule speaks for a check the grader has") {
  for (const DiagnosisRule& r : diagnosis_rules()) {
    CAPTURE(r.name);
    CHECK(find_check(r.check) != nullptr);
  }
}

TEST_CASE("diagnose: the message gets the diagnosis after a dash, and stays as it is without one") {
  Case c("cull.normal", "Np", oj{-1, 2, 3}, oj{1, -2, -3});
  c.run();
  CHECK(with_diagnosis("cull: polygon 0: Np: ...", c.d)
            .rfind("cull: polygon 0: Np: ... \u2014 Np is turned round", 0) == 0);
  Case n("cull.normal", "Np", oj{-1, 2, 3}, oj{1, -2, -2.9});
  n.run();
  CHECK(with_diagnosis("cull: polygon 0: Np: ...", n.d) == "cull: polygon 0: Np: ...");
}

TEST_CASE("diagnose cull: Np turned round or normalised, V turned round") {
  Case c("cull.normal", "Np", oj{-1, 2, 3}, oj{1, -2, -3});
  Diagnosis g = c.run();
  CHECK(g.rule == "cull.Np-turned-round");
  CHECK(has(g.text, "the winding is flipped"));
  SUBCASE("a mirrored (or ccw) object's polygon: the orientation E9 applies") {
    c.r["orientation"] = -1;
    CHECK(has(c.run().text, "orientation -1"));
  }
  SUBCASE("near misses") {
    Case almost("cull.normal", "Np", oj{-1, 2, 3}, oj{1, -2, -2.9});  // not exactly -Np
    CHECK(almost.run().rule == "");
    Case p0("cull.normal", "P0", oj{-1, 2, 3}, oj{1, -2, -3});  // a corner is not a normal
    CHECK(p0.run().rule == "");
    Case zero("cull.normal", "Np", oj{0, 0, 0}, oj{0, 0, 0});
    CHECK(zero.run().rule == "");
  }
  // |(0, 3, 4)| = 5, so Np / |Np| = (0, 0.6, 0.8).
  Case unit("cull.normal", "Np", oj{0, 3, 4}, oj{0, 0.6, 0.8});
  g = unit.run();
  CHECK(g.rule == "cull.Np-normalised");
  CHECK(has(g.text, "|Np| = 5, twice the polygon's area"));
  Case other("cull.normal", "Np", oj{0, 3, 4}, oj{0.6, 0, 0.8});  // length 1, another direction
  CHECK(other.run().rule == "");
  Case v("cull.normal", "V", oj{1, 2, 3}, oj{-1, -2, -3});
  CHECK(v.run().rule == "cull.V-turned-round");
}

TEST_CASE(
    "diagnose cull: the verdict inverted on every polygon, or against the submission's own Np . V") {
  Case c("cull.verdict", "verdict", "visible", "culled");
  c.s = {{"Np_dot_V", 2}, {"verdict", "culled"}};
  c.d.polygons = 3, c.d.inverted = 3;
  Diagnosis g = c.run();
  CHECK(g.rule == "cull.verdict-all-inverted");
  CHECK(has(g.text, "every one of the 3 polygons"));
  c.d.inverted = 2;  // one polygon right: not every one
  g = c.run();
  CHECK(g.rule == "cull.verdict-against-own-Np.V");
  CHECK(has(g.text, "your own Np . V = 2 is > 0, yet culled"));
  c.d.polygons = 1, c.d.inverted = 1;  // one polygon says nothing of the others
  CHECK(c.run().rule == "cull.verdict-against-own-Np.V");
  SUBCASE(
      "the submission's verdict agrees with its own (wrong) Np . V: the normal is to blame, not the test") {
    c.s["Np_dot_V"] = -2;
    CHECK(c.run().rule == "");
  }
  SUBCASE("Np . V = 0 is not > 0: E9 culls it") {
    Case z("cull.verdict", "verdict", "culled", "visible");
    z.s = {{"Np_dot_V", 0}};
    CHECK(has(z.run().text, "is <= 0, yet visible"));
  }
}

TEST_CASE("diagnose clip: divided by w before clipping") {
  // (2, 1, 1.5, 2) / 2 = (1, 0.5, 0.75, 1).
  Case c("clip.project", "clip[0]", oj{2, 1, 1.5, 2}, oj{1, 0.5, 0.75, 1});
  Diagnosis g = c.run();
  CHECK(g.rule == "clip.divided-by-w");
  CHECK(has(g.text, "divided by w = 2"));
  Case almost("clip.project", "clip[0]", oj{2, 1, 1.5, 2}, oj{1, 0.5, 0.75, 1.1});
  CHECK(almost.run().rule == "");
  Case eye("clip.project", "eye[0]", oj{2, 1, 1.5, 2}, oj{1, 0.5, 0.75, 1});
  CHECK(eye.run().rule == "");
}

TEST_CASE("diagnose clip: t from the wrong end, t negated, the vertex not made with t") {
  // Right plane of the triangle A = (0, 0, 0.5, 1), B = (3, 0, 0.5, 1), C = (0, 1, 0.5, 1): on
  // edge A -> B, b0 = 1, b1 = -2, t = 1/3 (test_grade.cpp's clip_record).
  const oj before = {{0, 0, 0.5, 1}, {3, 0, 0.5, 1}, {0, 1, 0.5, 1}};
  auto crossing = [](double t, oj vertex) {
    return oj{{"edge", {0, 1}}, {"b0", 1}, {"b1", -2}, {"t", t}, {"vertex", vertex}};
  };
  Case c("clip.crossings", "t", 1.0 / 3, 2.0 / 3);
  c.r = crossing(1.0 / 3, {1, 0, 0.5, 1}), c.s = crossing(2.0 / 3, {2, 0, 0.5, 1});
  Diagnosis g = c.run();
  CHECK(g.rule == "clip.t-from-outside-end");
  CHECK(has(g.text, "t = 1 - 0.3333"));
  CHECK(has(g.text, "b0 = 1 > 0"));
  SUBCASE("near misses") {
    Case half("clip.crossings", "t", 1.0 / 3, 0.5);
    half.r = c.r, half.s = crossing(0.5, {1.5, 0, 0.5, 1});
    CHECK(half.run().rule == "");
    c.s["edge"] = {1, 0};  // another edge's crossing: its t says nothing of this one's
    CHECK(c.run().rule == "");
  }
  Case neg("clip.crossings", "t", 1.0 / 3, -1.0 / 3);
  neg.r = c.r, neg.s = crossing(-1.0 / 3, {-1, 0, 0.5, 1});
  CHECK(neg.run().rule == "clip.t-negated");

  // t agrees; the vertex is B + t (A - B) = (3 - 1, 0, 0.5, 1) = (2, 0, 0.5, 1): from the outside
  // end.
  Case v("clip.crossings", "vertex", oj{1, 0, 0.5, 1}, oj{2, 0, 0.5, 1});
  v.r = crossing(1.0 / 3, {1, 0, 0.5, 1}), v.s = crossing(1.0 / 3, {2, 0, 0.5, 1});
  v.d.before = &before;
  g = v.run();
  CHECK(g.rule == "clip.vertex-not-with-t");
  CHECK(has(g.text, "P1 + t (P0 - P1)"));
  v.g = {1.5, 0, 0.5, 1}, v.s["vertex"] = v.g;  // neither end's
  g = v.run();
  CHECK(g.rule == "clip.vertex-not-with-t");
  CHECK(has(g.text, "is not P0 + t (P1 - P0) = [1, 0, 0.5, 1]"));
  SUBCASE(
      "a vertex off by 1e-7: beyond the tolerance, but within what the tolerated t could explain") {
    v.g = {1 + 1e-7, 0, 0.5, 1};
    CHECK(v.run().rule == "");
  }
  SUBCASE("without the polygon before the plane, nothing is sure") {
    v.d.before = nullptr;
    CHECK(v.run().rule == "");
  }
}

TEST_CASE("diagnose screen: not divided, inv_w = w, y not flipped, width and height swapped") {
  Case c("screen.divide", "ndc", oj{0.5, 1, 0.5}, oj{1, 2, 1});
  c.r = {{"clip", {1, 2, 1, 2}}};
  Diagnosis g = c.run();
  CHECK(g.rule == "screen.ndc-not-divided");
  CHECK(has(g.text, "divides them by w = 2"));
  c.g = {1, 2, 0.5};
  CHECK(c.run().rule == "");
  Case w("screen.divide", "inv_w", 0.5, 2);
  w.r = c.r;
  g = w.run();
  CHECK(g.rule == "screen.inv_w-is-w");
  CHECK(has(g.text, "1/w = 0.5"));

  // H = 8: py = 2 mirrored is 8 - 2 = 6.
  Case y("screen.viewport", "pixel", oj{3, 2}, oj{3, 6});
  y.d.width = 8, y.d.height = 8;
  g = y.run();
  CHECK(g.rule == "screen.y-not-flipped");
  CHECK(has(g.text, "py = 6 = 8 - 2"));
  y.g = {3, 6.5};
  CHECK(y.run().rule == "");
  y.g = {2.9, 6};
  CHECK(y.run().rule == "");

  // W = 8, H = 4: px = 6 scaled by H instead of W is 6 * 4 / 8 = 3; py = 1 scaled by W is 2.
  Case s("screen.viewport", "pixel", oj{6, 1}, oj{3, 1});
  s.d.width = 8, s.d.height = 4;
  g = s.run();
  CHECK(g.rule == "screen.width-height-swapped");
  CHECK(g.text == "px is scaled by the height H = 4: E15 scales px by the width, W = 8");
  s.g = {6, 2};
  CHECK(s.run().text == "py is scaled by the width W = 8: E15 scales py by the height, H = 4");
  s.d.width = 4;  // a square image: nothing to swap
  CHECK(s.run().rule == "");
}

TEST_CASE("diagnose raster: the pixels against the span E17 gives, from xstart to xend") {
  Divergence d;
  d.check = "raster.coverage", d.width = 64;
  SUBCASE("centres exactly on both edges: the top-left rule") {
    const oj ref = {{"xstart", 21.5}, {"xend", 23.5}, {"first", 21}, {"last", 22}};
    d.ref = &ref, d.missing = {{21, 21}}, d.extra = {{23, 23}};
    const Diagnosis g = diagnose(d);
    CHECK(g.rule == "raster.against-E17");
    CHECK(has(
        g.text,
        "pixel 21's centre 21.5 is exactly on xstart; pixel 23's centre 23.5 is exactly on xend"));
    CHECK(has(g.text, "top-left rule"));
  }
  SUBCASE("no span in the reference: the submission's own xend") {
    const oj sub = {{"xstart", 46.9}, {"xend", 47.4731}, {"first", 47}, {"last", 47}};
    d.sub = &sub, d.extra = {{47, 47}};
    const Diagnosis g = diagnose(d);
    CHECK(has(g.text, "pixel 47's centre 47.5 is right of your xend = 47.4731"));
    CHECK(!has(g.text, "top-left"));
  }
  SUBCASE("a pixel E17 puts in, missing; one left of xstart, extra") {
    const oj ref = {{"xstart", 21.4}, {"xend", 23.6}, {"first", 21}, {"last", 23}};
    const oj sub = {{"xstart", 19.4}, {"xend", 22.6}, {"first", 19}, {"last", 22}};
    d.ref = &ref, d.sub = &sub, d.missing = {{23, 23}}, d.extra = {{19, 20}};
    const Diagnosis g = diagnose(d);
    CHECK(has(g.text, "pixel 23's centre 23.5 is in [xstart, xend) = [21.4, 23.6)"));
    CHECK(has(g.text, "pixels 19 to 20 (centres 19.5 to 20.5) are left of xstart = 21.4"));
  }
  SUBCASE(
      "a whole span missing says no more than the message, unless its one pixel's centre is on xstart") {
    oj ref = {{"xstart", 21.5}, {"xend", 22.2}, {"first", 21}, {"last", 21}};
    d.ref = &ref, d.missing = {{21, 21}};
    CHECK(has(diagnose(d).text, "pixel 21's centre 21.5 is exactly on xstart"));
    ref["xstart"] = 21.4;
    CHECK(diagnose(d).rule == "");
  }
  SUBCASE(
      "a near miss: E17 with these ends would hold the pixel the reference leaves out, so something else is wrong") {
    const oj ref = {{"xstart", 21.4}, {"xend", 23.6}, {"first", 21}, {"last", 22}};
    d.ref = &ref, d.extra = {{23, 23}};
    CHECK(diagnose(d).rule == "");
  }
  SUBCASE("pixels beyond the image's right side") {
    const oj ref = {{"xstart", 60.2}, {"xend", 66.7}, {"first", 60}, {"last", 63}};
    d.ref = &ref, d.extra = {{64, 65}};
    CHECK(
        diagnose(d).text ==
        "pixels 64 to 65 (centres 64.5 to 65.5) are outside the image (columns 0 to 63): a span holds only the image's pixels");
    d.extra = {{63, 64}};  // half in, half out: no sure story
    CHECK(diagnose(d).rule == "");
  }
}

TEST_CASE(
    "diagnose raster: xstart at the row's top or bottom instead of the scanline through the centres") {
  // The left edge (10, 10) -> (20, 30): x(y) = 10 + (y - 10) / 2, so x(17.5) = 13.75, x(17) = 13.5,
  // x(18) = 14.
  Case c("raster.edges", "xstart", 13.75, 13.5);
  c.r = {
      {"scanline", 17},
      {"edges", {{{"from", {10, 10}}, {"to", {20, 30}}}, {{"from", {30, 10}}, {"to", {30, 30}}}}}};
  Diagnosis g = c.run();
  CHECK(g.rule == "raster.x-off-the-centres");
  CHECK(has(g.text, "xstart is the left edge's x at y = 17, the pixel row's top"));
  c.g = 14;
  CHECK(has(c.run().text, "at y = 18, the pixel row's bottom"));
  c.g = 13.6;
  CHECK(c.run().rule == "");
  Case v("raster.edges", "xend", 30, 30.5);  // the right edge is upright: x is 30 on every row
  v.r = c.r;
  CHECK(v.run().rule == "");
}

TEST_CASE("diagnose depth: perspective-correct depth, depth at the pixel's edge") {
  // The span x = 0 .. 4, zs = 0.2 .. 0.6, F = 2 D so (F - D)/F = 0.5; pixel 1, centre 1.5, t =
  // 0.375. E18: 0.2 + 0.375 * 0.4 = 0.35. E26 with 1/ze ~ 1 - zs/2: ia = 0.9, ib = 0.7: (0.625 *
  // 0.2 * 0.9 + 0.375 * 0.6 * 0.7) / (0.625 * 0.9 + 0.375 * 0.7) = 0.27 / 0.825 = 18/55. At the
  // pixel's left edge, x = 1: 0.2 + 0.25 * 0.4 = 0.3.
  const oj span = {{"xstart", 0}, {"xend", 4}, {"z", {0.2, 0.6}}};
  Case c("depth.z", "z", double(float(0.35)), double(float(18.0 / 55)));
  c.r = {{"pixel", {1, 5}}};
  c.d.span = &span, c.d.far_ratio = 0.5, c.d.depth_format = "float32";
  CHECK(c.run().rule == "depth.perspective-correct");
  SUBCASE("near misses") {
    c.g = 0.3273;
    CHECK(c.run().rule == "");
    c.g = double(float(18.0 / 55)), c.d.depth_format = "";  // a format the rule does not know
    CHECK(c.run().rule == "");
    c.d.depth_format = "float32", c.d.far_ratio = 0;  // no P to undo E14 with
    CHECK(c.run().rule == "");
  }
  c.g = double(float(0.3));
  const Diagnosis g = c.run();
  CHECK(g.rule == "depth.at-the-left-edge");
  CHECK(has(g.text, "E18 at x = 1, the pixel's left edge"));
  SUBCASE(
      "the depth starter's za everywhere is za, not E18 at the left edge, though the clamp takes that to za too") {
    // The span x = 0.4 .. 4.4, zs = 0.2 .. 0.6; pixel 0: E18 at its centre 0.5 is 0.2 + 0.1 / 4 *
    // 0.4 = 0.21; at its left edge x = 0, left of xstart, 0.16 is clamped to za = 0.2.
    const oj off = {{"xstart", 0.4}, {"xend", 4.4}, {"z", {0.2, 0.6}}};
    Case z("depth.z", "z", double(float(0.21)), double(float(0.2)));
    z.r = {{"pixel", {0, 5}}};
    z.d.span = &off, z.d.far_ratio = 0.5, z.d.depth_format = "float32";
    CHECK(z.run().rule == "depth.za-everywhere");
    z.r = {{"pixel", {1, 5}}};  // pixel 1, centre 1.5: E18 gives 0.2 + 1.1 / 4 * 0.4 = 0.31
    z.e = double(float(0.31));
    CHECK(z.run().rule == "depth.za-everywhere");
    z.g = double(float(0.2 + 1e-5));  // not za
    CHECK(z.run().rule == "");
  }
}

TEST_CASE("diagnose depth: the buffer cleared wrong, a tie kept, the test turned round") {
  Case c("depth.test", "Z_before", 1, 0);
  Diagnosis g = c.run();
  CHECK(g.rule == "depth.cleared-not-to-far");
  CHECK(has(g.text, "E19 clears the z-buffer to 1, the far plane, not 0"));
  Case later("depth.test", "Z_before", 0.5, 0);  // something was kept there: not the clear value
  CHECK(later.run().rule == "");

  Case t("depth.test", "kept", false, true);
  t.s = {{"z", 0.5}, {"Z_before", 0.5}};
  CHECK(t.run().rule == "depth.tie-kept");
  t.d.depth_test = false;  // E18 alone: the plan skipped the test, Z is not what decided
  CHECK(t.run().rule == "");
  t.d.depth_test = true;
  t.s = {{"z", 0.7}, {"Z_before", 0.5}};
  g = t.run();
  CHECK(g.rule == "depth.farther-kept");
  CHECK(has(g.text, "your z = 0.7 is farther than your Z = 0.5"));
  SUBCASE(
      "a near miss: kept, and nearer by the submission's own numbers (its z within the tolerance of the reference's)") {
    t.s = {{"z", 0.5}, {"Z_before", 0.50000001}};
    CHECK(t.run().rule == "");
  }
  Case r("depth.test", "kept", true, false);
  r.s = {{"z", 0.3}, {"Z_before", 0.5}};
  CHECK(r.run().rule == "depth.nearer-rejected");
}

TEST_CASE(
    "diagnose shade: N not of length 1, a vector turned round, a negative diffuse term, specular behind") {
  // 0.99 (0, 0.6, 0.8) = (0, 0.594, 0.792).
  Case c("shade.terms", "reflection.N", oj{0, 0.6, 0.8}, oj{0, 0.594, 0.792});
  Diagnosis g = c.run();
  CHECK(g.rule == "shade.not-unit");
  CHECK(has(g.text, "|N| = 0.99: E22 normalises the interpolated normal before E24"));
  Case flat("shade.terms", "N", oj{0, 0, 1}, oj{0, 0, 2});
  CHECK(flat.run().text == "|N| = 2: N is not normalised; E24 takes unit vectors");
  // V = eye - P = (0, 3, 4), left at length 5.
  Case v("shade.terms", "lights[0].V", oj{0, 0.6, 0.8}, oj{0, 3, 4});
  CHECK(v.run().text == "|V| = 5: V is not normalised; E24 takes unit vectors");
  v.g = {3, 0, 4};
  CHECK(v.run().text == "|V| = 5: E24 takes unit vectors");
  // the interpolated N is not unit
  Case values("shade.values", "values.N", oj{0, 0.6, 0.8}, oj{0, 0.594, 0.792});
  CHECK(values.run().rule == "");
  // unit, another direction
  Case turned("shade.terms", "reflection.N", oj{0, 0.6, 0.8}, oj{0.6, 0, 0.8});
  CHECK(turned.run().rule == "");

  Case l("shade.terms", "lights[0].L", oj{0.6, 0, 0.8}, oj{-0.6, 0, -0.8});
  CHECK(has(l.run().text, "L is turned round"));
  Case r("shade.terms", "reflection.lights[1].R", oj{0.6, 0, 0.8}, oj{-0.6, 0, -0.8});
  CHECK(has(r.run().text, "R is turned round"));
  // unit, but not -L
  Case near_l("shade.terms", "lights[0].L", oj{0.6, 0, 0.8}, oj{-0.8, 0, -0.6});
  CHECK(near_l.run().rule == "");

  Case dif("shade.terms", "lights[0].kd_Ii_max0_NL", oj{0, 0, 0}, oj{-0.1, -0.1, -0.1});
  CHECK(dif.run().rule == "shade.diffuse-negative");
  dif.g = {0.1, 0.1, 0.1};
  CHECK(dif.run().rule == "");

  Case spec("shade.terms", "reflection.lights[0].specular", oj{0, 0, 0}, oj{0.2, 0.2, 0.2});
  spec.r = {{"reflection", {{"lights", {{{"N_dot_L", -0.3}, {"specular", {0, 0, 0}}}}}}}};
  g = spec.run();
  CHECK(g.rule == "shade.specular-behind");
  CHECK(has(g.text, "N.L = -0.3 <= 0"));
  spec.r["reflection"]["lights"][0]["N_dot_L"] = 0.3;
  CHECK(spec.run().rule == "");
}

TEST_CASE(
    "diagnose: hostile values (strings, NaN, wrong sizes, missing records) get no diagnosis and no crash") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const DiagnosisRule& rule : diagnosis_rules()) {
    CAPTURE(rule.name);
    for (const oj& v : {oj("x"), oj(nan), oj::array(), oj{1, "y", 3}, oj{nan, nan, nan, nan},
                        oj(nullptr), oj::object()}) {
      Divergence d;
      d.check = rule.check, d.path = "Np";
      d.expected = &v, d.got = &v;
      for (const char* path : {"Np", "V", "t", "vertex", "clip[0]", "ndc", "inv_w", "pixel",
                               "xstart", "z", "Z_before", "kept", "verdict", "reflection.N",
                               "lights[0].L", "lights[9].specular", "lights[x].specular"}) {
        d.path = path;
        d.ref = &v, d.sub = &v, d.before = &v, d.span = &v;
        CHECK(diagnose(d).rule == "");
      }
    }
  }
}
