// The hard-case suite (src/robust): every case holds in exact arithmetic, the depth-precision
// table agrees with E14, and the checkers the cases rely on do report failures when fed them.
//
// Every expected value below is worked out from the property's definition, by hand or by an
// independent computation here; none is copied from the program's output.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "pipeline/stages.h"
#include "robust/hard_cases.h"
#include "scene/load.h"

using namespace pt;

namespace {

const std::vector<std::string> kIds = {
    "watertight-fan",
    "watertight-strip",
    "watertight-split-quads",
    "watertight-rotated-grid",
    "vertex-order",
    "integer-shift",
    "near-centre-vertices",
    "near-plane",
    "huge-coordinates",
    "slivers-needles",
    "zero-area",
    "long-edge-drift",
    "t-junction",
    "non-finite-input",
};

HardCaseResult exact(const std::string& id) {
  const HardCaseResult r = run_hard_case(id, Arithmetic::Exact);
  CHECK(r.id == id);
  CHECK_FALSE(r.property.empty());
  CHECK_MESSAGE(r.holds, id << ": " << r.detail);
  return r;
}

// A coverage case must find centres to check (else it checks nothing) and none may be off.
void covered_exactly_once(const HardCaseResult& r) {
  CHECK(r.numbers.at("inside") > 0);
  CHECK(r.numbers.at("missing") == 0);
  CHECK(r.numbers.at("doubled") == 0);
  CHECK(r.numbers.at("stray") == 0);
}

PixelPoint P(double x, double y) { return {x, y}; }

RasterOut raster(int w, int h, const std::vector<Outline>& polys,
                 Arithmetic a = Arithmetic::Exact) {
  Scene s;
  s.width = w, s.height = h, s.arithmetic = a;
  ScreenOut screen;
  for (uint32_t k = 0; k < polys.size(); ++k) {
    for (const PixelPoint& p : polys[k])
      screen.vertices.push_back({double(p.x), double(p.y), 0.5, 1.0});
    screen.close(k);
  }
  return raster_stage(s, screen, nullptr);
}

std::filesystem::path temp_dir() {
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() / ("pipetrace-test-hard-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

// ---- The suite's shape ------------------------------------------------------------------------

TEST_CASE("hard cases: the ids come in a stable order, and an unknown id is refused") {
  CHECK(hard_case_ids() == kIds);
  CHECK(hard_case_ids() == hard_case_ids());
  CHECK_THROWS_AS(run_hard_case("no-such-case", Arithmetic::Exact), std::invalid_argument);
}

// ---- Every case holds in exact arithmetic, one test per case ------------------------------------

TEST_CASE("hard case watertight-fan holds in exact") {
  covered_exactly_once(exact("watertight-fan"));
}
TEST_CASE("hard case watertight-strip holds in exact") {
  covered_exactly_once(exact("watertight-strip"));
}
TEST_CASE("hard case watertight-split-quads holds in exact") {
  const HardCaseResult r = exact("watertight-split-quads");
  covered_exactly_once(r);
  CHECK(r.numbers.at("differ") == 0);
}
TEST_CASE("hard case watertight-rotated-grid holds in exact") {
  covered_exactly_once(exact("watertight-rotated-grid"));
}
TEST_CASE("hard case vertex-order holds in exact") {
  const HardCaseResult r = exact("vertex-order");
  covered_exactly_once(r);  // in exact the first order also matches the reference
  CHECK(r.numbers.at("differ") == 0);
}
TEST_CASE("hard case integer-shift holds in exact") {
  const HardCaseResult r = exact("integer-shift");
  CHECK(r.numbers.at("differ_x") == 0);
  CHECK(r.numbers.at("differ_y") == 0);
}
TEST_CASE("hard case near-centre-vertices holds in exact") {
  covered_exactly_once(exact("near-centre-vertices"));
}
TEST_CASE("hard case near-plane holds in exact") {
  const HardCaseResult r = exact("near-plane");
  CHECK(r.numbers.at("w_not_positive") == 0);
  CHECK(r.numbers.at("not_finite") == 0);
  CHECK(r.numbers.at("differ") == 0);
  // zs in [0, 1] up to E13's rounding (a few ulp), so D <= ze <= F (E14 inverted).
  CHECK(r.numbers.at("zs_min") >= -1e-15);
  CHECK(r.numbers.at("zs_max") <= 1 + 1e-15);
}
TEST_CASE("hard case huge-coordinates holds in exact") {
  const HardCaseResult r = exact("huge-coordinates");
  covered_exactly_once(r);
  CHECK(r.numbers.at("not_finite") == 0);
  CHECK(r.numbers.at("w_not_positive") == 0);
}
TEST_CASE("hard case slivers-needles holds in exact") {
  const HardCaseResult r = exact("slivers-needles");
  CHECK(r.numbers.at("fragments") > 0);
  CHECK(r.numbers.at("bad_weight") == 0);
  CHECK(r.numbers.at("bad_depth") == 0);
  CHECK(r.numbers.at("differ") == 0);
}
TEST_CASE("hard case zero-area holds in exact") {
  const HardCaseResult r = exact("zero-area");
  CHECK(r.numbers.at("degenerate_pixels") == 0);
  // In exact the three "zero only after snapping" polygons are zero-area too: nothing expected.
  CHECK(r.numbers.at("expected") == 0);
}
TEST_CASE("hard case long-edge-drift holds in exact") {
  const HardCaseResult r = exact("long-edge-drift");
  covered_exactly_once(r);
  CHECK(r.numbers.at("scanlines") == 4096);
}
TEST_CASE("hard case t-junction holds in exact") {
  const HardCaseResult r = exact("t-junction");
  covered_exactly_once(r);  // the split version
  // The unsplit version shows the cracks, and they are exactly the centres in the sliver.
  CHECK(r.numbers.at("cracks_unsplit") > 0);
  CHECK(r.numbers.at("cracks_unsplit") == r.numbers.at("gap_centres"));
  CHECK(r.numbers.at("doubled_unsplit") == 0);
}
TEST_CASE("hard case non-finite-input holds in exact") {
  const HardCaseResult r = exact("non-finite-input");
  CHECK(r.numbers.at("refused") == r.numbers.at("cases"));
}

// ---- Case 8: depth precision against E14
// ---------------------------------------------------------

namespace {

// E14: zs = F (1 - D / ze) / (F - D), so dzs/dze = F D / ((F - D) ze^2); one depth level is
// 1 / (2^n - 1) for unorm and the spacing of floats at zs for float32.
double e14_separation(DepthFormat f, double D, double F, double ze) {
  const double zs = F * (1 - D / ze) / (F - D);
  const float z = float(zs);
  const double level = f == DepthFormat::Unorm16   ? 1.0 / 65535
                       : f == DepthFormat::Unorm24 ? 1.0 / 16777215
                                                   : double(std::nextafter(z, 2.0f)) - double(z);
  return level / (F * D / ((F - D) * ze * ze));
}

}  // namespace

TEST_CASE("depth precision: measured separations agree with E14 within a factor of 3") {
  const std::vector<DepthPrecisionRow> rows = depth_precision_table();
  // 3 formats x the (F, ze) pairs with ze inside [D, F): F = 10: ze 2; F = 100: 2, 10;
  // F = 1000, 1e4, 1e5: 2, 10, 100. That is 1 + 2 + 3 * 3 = 12 rows per format.
  REQUIRE(rows.size() == 36);
  for (const DepthPrecisionRow& r : rows) {
    const std::string format = to_string(r.format);
    CAPTURE(format);
    CAPTURE(r.F);
    CAPTURE(r.ze);
    CHECK(r.D == 1);
    CHECK(r.ze < r.F);
    CHECK(r.predicted == doctest::Approx(e14_separation(r.format, r.D, r.F, r.ze)).epsilon(1e-9));
    CHECK(r.smallest_separation > r.predicted / 3);
    CHECK(r.smallest_separation < r.predicted * 3);
  }
}

TEST_CASE("depth precision: the separation grows with ze and with F / D as E14 says") {
  std::map<std::tuple<int, double, double>, double> m;  // (format, F, ze) -> measured
  for (const DepthPrecisionRow& r : depth_precision_table())
    m[{int(r.format), r.F, r.ze}] = r.smallest_separation;
  for (DepthFormat f : {DepthFormat::Float32, DepthFormat::Unorm16, DepthFormat::Unorm24}) {
    const std::string format = to_string(f);
    CAPTURE(format);
    // With ze: E14 gives ze^2 (for unorm exactly; float32's level also changes with zs), so
    // from ze = 2 to 10 the measured ratio is near the predicted one, about 25.
    for (double F : {1e3, 1e4, 1e5}) {
      CAPTURE(F);
      const double m2 = m.at({int(f), F, 2.0}), m10 = m.at({int(f), F, 10.0}),
                   m100 = m.at({int(f), F, 100.0});
      CHECK(m2 < m10);
      CHECK(m10 < m100);
      const double want = e14_separation(f, 1, F, 10) / e14_separation(f, 1, F, 2);
      CHECK(m10 / m2 > want / 1.5);
      CHECK(m10 / m2 < want * 1.5);
    }
    // With F / D: the factor (F - D) / F grows from 0.9 (F = 10) towards 1. The measured ratio
    // follows the predicted one, and where E14 says it grows by more than 5 % it grows.
    for (double ze : {2.0, 10.0}) {
      const std::vector<double> Fs = ze == 2.0 ? std::vector<double>{10, 100, 1e3, 1e4, 1e5}
                                               : std::vector<double>{100, 1e3, 1e4, 1e5};
      for (size_t k = 0; k + 1 < Fs.size(); ++k) {
        CAPTURE(ze);
        CAPTURE(Fs[k]);
        const double got = m.at({int(f), Fs[k + 1], ze}) / m.at({int(f), Fs[k], ze});
        const double want = e14_separation(f, 1, Fs[k + 1], ze) / e14_separation(f, 1, Fs[k], ze);
        CHECK(got > want / 1.5);
        CHECK(got < want * 1.5);
        if (want > 1.05) CHECK(got > 1);
      }
    }
  }
}

// ---- The checkers can fail
// ------------------------------------------------------------------------

TEST_CASE("checker: a doubled span, a missing pixel and a stray pixel are each reported") {
  // The square [1, 5) x [1, 5) on an 8 x 8 image: centres i + 1/2 with 1 <= i + 1/2 < 5, so
  // i, j = 1..4: 16 pixels, each covered once.
  const Outline square = {P(1, 1), P(5, 1), P(5, 5), P(1, 5)};
  const RasterOut r = raster(8, 8, {square});
  const CentreTest ref(square, Arithmetic::Exact);
  Coverage good(8, 8);
  good.add(r);
  const CoverageCheck ok = check_coverage(good, ref.fn());
  CHECK(ok.inside == 16);
  CHECK(ok.ok());

  SUBCASE("the same span twice: its 4 pixels are doubled") {
    Coverage c = good;
    c.add_span(2, 1, 4);
    const CoverageCheck k = check_coverage(c, ref.fn());
    CHECK(k.doubled == 4);
    CHECK(k.missing == 0);
    CHECK_FALSE(k.ok());
  }
  SUBCASE("a span one pixel short: one pixel missing") {
    RasterOut cut = r;
    REQUIRE(cut.spans.size() == 4);
    cut.spans[1].last -= 1;
    Coverage c(8, 8);
    c.add(cut);
    const CoverageCheck k = check_coverage(c, ref.fn());
    CHECK(k.missing == 1);
    CHECK(k.doubled == 0);
    CHECK_FALSE(k.ok());
  }
  SUBCASE("a pixel outside the square: one stray") {
    Coverage c = good;
    c.add_span(6, 6, 6);
    const CoverageCheck k = check_coverage(c, ref.fn());
    CHECK(k.stray == 1);
    CHECK_FALSE(k.ok());
  }
  SUBCASE("a crack: two squares one pixel apart against the outline of their union") {
    // [0, 4) x [0, 4) and [5, 8) x [0, 4) leave the centres of column 4, rows 0..3, uncovered.
    Coverage c(8, 8);
    c.add(
        raster(8, 8, {{P(0, 0), P(4, 0), P(4, 4), P(0, 4)}, {P(5, 0), P(8, 0), P(8, 4), P(5, 4)}}));
    const CoverageCheck k = check_coverage(
        c, CentreTest(Outline{P(0, 0), P(8, 0), P(8, 4), P(0, 4)}, Arithmetic::Exact).fn());
    CHECK(k.inside == 32);
    CHECK(k.missing == 4);
    CHECK(k.doubled == 0);
  }
}

TEST_CASE("reference: the centre test follows E17 by hand, snapped for exact, as given otherwise") {
  // The 3 x 3 square split on the diagonal (0,0)-(3,3), which passes through the centres
  // (k + 1/2, k + 1/2): the upper triangle has the diagonal as its left edge and keeps those
  // centres (i >= j, 6 pixels); the lower has it as its right edge (i < j, 3 pixels).
  for (Arithmetic a : {Arithmetic::Exact, Arithmetic::Float, Arithmetic::Double}) {
    const CentreTest upper(Outline{P(0, 0), P(3, 0), P(3, 3)}, a),
        lower(Outline{P(0, 0), P(3, 3), P(0, 3)}, a);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        CAPTURE(i);
        CAPTURE(j);
        CHECK(upper.inside(i, j) == (i >= j));
        CHECK(lower.inside(i, j) == (i < j));
      }
  }
  // A left edge at x = 1.5 + 1/512: snapped (ties to even, 384.5 -> 384) it is x = 1.5 and the
  // centres of column 1 are inside; as given they are 1/512 px left of it, outside.
  const Outline t = {P(1.5 + 1.0 / 512, 0.5), P(5.5, 4.5), P(1.5 + 1.0 / 512, 4.5)};
  CHECK(CentreTest(t, Arithmetic::Exact).inside(1, 3));
  CHECK_FALSE(CentreTest(t, Arithmetic::Double).inside(1, 3));
  // A ring: outer and inner outlines together make a hole.
  const Outline outer = {P(0, 0), P(6, 0), P(6, 6), P(0, 6)},
                inner = {P(2, 2), P(4, 2), P(4, 4), P(2, 4)};
  const CentreTest ring({outer, inner}, Arithmetic::Exact);
  CHECK(ring.inside(0, 0));
  CHECK_FALSE(ring.inside(2, 2));
  CHECK_FALSE(ring.inside(3, 3));
  CHECK(ring.inside(4, 4));
}

// ---- Float and double: report what breaks, and check that a break is real
// ----------------------------

namespace {

// The lecture's incremental E16 in precision T, written out again from the lecture (x starts at
// the first scanline's centre and adds dx/dy per scanline), against E16 in long double on the
// same vertices: returns the pixels whose coverage must differ, and the largest |x - E16|.
template <class T>
std::pair<long, double> incremental_vs_exact(double x0, double x1, double H) {
  const T tx = T(x0), bx = T(x1), ty = T(0), by = T(H);
  const T dxdy = (bx - tx) / (by - ty);
  T x = tx + (T(0) + T(0.5) - ty) * dxdy;
  long differ = 0;
  double drift = 0;
  for (int j = 0; j < int(H); ++j, x += dxdy) {
    const long double truth = (long double)x0 + (j + 0.5L) * ((long double)x1 - x0) / H;
    drift = std::max(drift, double(std::abs((long double)x - truth)));
    // The first centre at or right of x (E17), for both: they differ by the centres between.
    const long fi = long(std::ceil((long double)x - 0.5L)), ti = long(std::ceil(truth - 0.5L));
    differ += std::labs(fi - ti);
  }
  return {differ, drift};
}

}  // namespace

TEST_CASE(
    "float and double: long-edge-drift breaks exactly when the incremental x crosses a centre") {
  // The case's parallelogram: left edge (0.3, 0) -> (0.3 + 409.6, 4096), right edge (3, 0) ->
  // (3 + 409.6, 4096), both of slope dx/dy = 0.1, which binary cannot hold.
  for (Arithmetic a : {Arithmetic::Float, Arithmetic::Double}) {
    const std::string arith = to_string(a);
    CAPTURE(arith);
    const auto left = a == Arithmetic::Float ? incremental_vs_exact<float>(0.3, 0.3 + 409.6, 4096)
                                             : incremental_vs_exact<double>(0.3, 0.3 + 409.6, 4096);
    const auto right = a == Arithmetic::Float
                           ? incremental_vs_exact<float>(3.0, 3.0 + 409.6, 4096)
                           : incremental_vs_exact<double>(3.0, 3.0 + 409.6, 4096);
    const HardCaseResult r = run_hard_case("long-edge-drift", a);
    MESSAGE(std::string(to_string(a)) << ": " << r.detail);
    CHECK(r.numbers.at("drift") ==
          doctest::Approx(std::max(left.second, right.second)).epsilon(1e-6));
    CHECK(r.numbers.at("drift") > 0);  // 0.1 is not a binary fraction: the running x does drift
    CHECK(r.numbers.at("differ") == double(left.first + right.first));
    CHECK(r.holds == (left.first + right.first == 0));
  }
}

TEST_CASE("float: the rotated grid breaks where float rounds a vertex onto a column of centres") {
  // watertight-rotated-grid's small grid: centre (12.3, 12.9), 16 cells of 0.85 px. At 0 degrees
  // its left side is x = 12.3 - 8 * 0.85, a hair right of 5.5 in double, exactly 5.5 in float:
  // float then draws the centres of column 5 (a left edge keeps its centres, E17) on the rows the
  // side spans, 12.9 - 6.8 = 6.1 to 19.7, i.e. y = 6.5 .. 19.5, 14 rows; the reference, on the
  // double vertices, does not. (At 90 degrees a side lands on the same column again.)
  const double x = 12.3 + (0 - 16 / 2.0) * 0.85;
  REQUIRE(x > 5.5);
  REQUIRE(float(x) == 5.5f);
  const HardCaseResult r = run_hard_case("watertight-rotated-grid", Arithmetic::Float);
  MESSAGE(r.detail);
  CHECK_FALSE(r.holds);
  CHECK(r.numbers.at("stray") >= 14);
  CHECK(r.numbers.at("missing") == 0);
  CHECK(r.numbers.at("doubled") == 0);  // inside, shared edges stay exact in float
}

TEST_CASE("float and double: every verdict agrees with the numbers behind it") {
  auto sum = [](const HardCaseResult& r) {
    return r.numbers.at("missing") + r.numbers.at("doubled") + r.numbers.at("stray");
  };
  for (Arithmetic a : {Arithmetic::Float, Arithmetic::Double}) {
    std::string broken;
    for (const std::string& id : hard_case_ids()) {
      const HardCaseResult r = run_hard_case(id, a);
      CAPTURE(id);
      CHECK_FALSE(r.detail.empty());
      if (!r.holds) broken += " " + id;
      if (id == "watertight-fan" || id == "watertight-strip" || id == "watertight-rotated-grid" ||
          id == "near-centre-vertices")
        CHECK(r.holds == (sum(r) == 0));
      if (id == "watertight-split-quads")
        CHECK(r.holds == (sum(r) == 0 && r.numbers.at("differ") == 0));
      if (id == "vertex-order") CHECK(r.holds == (r.numbers.at("differ") == 0));
      if (id == "integer-shift")
        CHECK(r.holds == (r.numbers.at("differ_x") + r.numbers.at("differ_y") == 0));
    }
    // Not a requirement either way: float and double are kept so a learner can watch them fail.
    MESSAGE(std::string(to_string(a)) << " breaks:" << (broken.empty() ? " nothing" : broken));
  }
}

// ---- Found by the suite, outside src/robust, and fixed ------------------------------------------

TEST_CASE("scene errors: an OBJ vertex of 1e999 names its line") {
  // tinyobjloader reads 1e999 as infinity; the loader must say which line holds it.
  const auto dir = temp_dir();
  std::ofstream(dir / "overflow.obj") << "v 0 0 5\nv 0 1 5\nv 1e999 0 5\nf 1 2 3\n";
  std::string msg;
  try {
    parse_scene(R"({"pipetrace": 1, "objects": [{"mesh": "overflow.obj"}]})", "t.json",
                dir.string());
  } catch (const InputError& e) {
    msg = e.what();
  }
  std::filesystem::remove_all(dir);
  CHECK_FALSE(msg.empty());
  CHECK_MESSAGE(msg.find("line 3") != std::string::npos, msg);
}

TEST_CASE("scene errors: finite transforms that overflow to NaN are refused") {
  // Every number here is finite, but scale 1e300 twice makes the matrix infinite, and the
  // rotation's zeros times infinity make NaN: world positions (E5) are NaN. E12's tests are
  // all false for NaN, so the clip stage passes such vertices on; the scene should be refused.
  const std::string text = R"({"pipetrace": 1, "objects": [{
      "transform": [{"scale": 1e300}, {"scale": 1e300}, {"rotate_z": 30}, {"scale": 1e-300}, {"scale": 1e-300}],
      "vertices": [[0, 0, 5], [0, 1, 5], [1, 0, 5]], "faces": [[0, 1, 2]]}]})";
  std::string msg;
  try {
    parse_scene(text, "t.json", ".");
  } catch (const InputError& e) {
    msg = e.what();
  }
  CHECK_MESSAGE(msg.find("objects[0].transform") != std::string::npos,
                "message: \"" << msg << "\"");
}
