// The hard-case suite: scenes where rasterizers are known to go wrong, each with the property
// that must hold, run in any of the rasterizer's arithmetics. `pipetrace hard-cases` prints
// which cases each arithmetic breaks; the tests require every case to hold for exact.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pipeline/types.h"
#include "scene/scene.h"

namespace pt {

struct HardCaseResult {
  std::string id;        // short name, e.g. "watertight-fan"
  std::string property;  // what must hold, in words
  bool holds = false;
  // numbers behind the verdict: counts of missing or doubled pixels, drift, ...
  std::string detail;
  // the same numbers by name ("missing", "doubled", ...), for tests
  std::map<std::string, double> numbers;
};

std::vector<std::string> hard_case_ids();
HardCaseResult run_hard_case(const std::string& id, Arithmetic arithmetic);

// Case 8: for each depth format and D/F ratio, the smallest separation of two parallel planes
// at a given ze that the z-buffer still keeps in the right order, and E14's prediction.
struct DepthPrecisionRow {
  DepthFormat format;
  double D, F, ze;
  double smallest_separation;  // measured by rendering
  double predicted;            // one depth level divided by dzs/dze = F D / ((F - D) ze^2)
};
std::vector<DepthPrecisionRow> depth_precision_table();

// ---- The checkers every case shares, exposed so the tests can show they report failures ----

// A vertex in pixel coordinates (x right, y down), as the rasterizer is given it.
struct PixelPoint {
  long double x, y;
};
using Outline = std::vector<PixelPoint>;

// Is the centre (i + 1/2, j + 1/2) inside a polygon? E17's fill rule written as a crossing
// count: inside iff an odd number of edges own the centre's scanline (y1 <= y < y2) and cross
// it at x <= i + 1/2. For a convex polygon that is xstart <= i + 1/2 < xend; the count also
// serves any simple polygon, one with holes (give the outer and inner outlines together), and
// the union of a tiling (give its outline). It shares no code with the rasterizer.
//   exact:         the vertices snapped to 1/256 pixel (E17, ties to even), decided in int64;
//   float, double: the vertices as given, in long double (what those arithmetics approximate).
class CentreTest {
 public:
  CentreTest(const std::vector<Outline>& outlines, Arithmetic arithmetic);
  CentreTest(const Outline& outline, Arithmetic arithmetic)
      : CentreTest(std::vector<Outline>{outline}, arithmetic) {}
  bool inside(int i, int j) const;
  std::function<bool(int, int)> fn() const {
    return [this](int i, int j) { return inside(i, j); };
  }

 private:
  struct Edge {
    long double x1, y1, x2, y2;  // y1 < y2; in 1/256 pixel for exact, else in pixels
  };
  bool exact_;
  std::vector<Edge> edges_;
  int i0_ = 0, i1_ = -1, j0_ = 0, j1_ = -1;  // no centre outside these can be inside
  std::vector<int64_t> snapped_;             // exact: x1, y1, x2, y2 per edge
};

// How many times spans cover each pixel.
class Coverage {
 public:
  Coverage(int width, int height) : w_(width), h_(height), n_(size_t(width) * height, 0) {}
  // The spans of ScreenOut polygons first <= k < last.
  void add(const RasterOut& raster, uint32_t first = 0, uint32_t last = UINT32_MAX);
  void add_span(int y, int first, int last);
  int at(int i, int j) const { return n_[size_t(j) * w_ + i]; }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  int w_, h_;
  std::vector<int32_t> n_;
};

struct CoverageCheck {
  long inside = 0;   // pixel centres the reference puts inside
  long missing = 0;  // inside, but covered by no span
  long doubled = 0;  // covered by two spans or more
  long stray = 0;    // outside, yet covered
  bool ok() const { return missing == 0 && doubled == 0 && stray == 0; }
  std::string text() const;  // "812 centres inside: 0 missing, 0 doubled, 0 stray"
  CoverageCheck& operator+=(const CoverageCheck& o);
};

// Every centre the reference puts inside must be covered exactly once, every other one never.
CoverageCheck check_coverage(const Coverage& coverage, const std::function<bool(int, int)>& inside);

}  // namespace pt
