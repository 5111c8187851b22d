// The hard-case suite: scenes where rasterizers are known to go wrong, each with the property
// that must hold, run in any of the rasterizer's arithmetics. `pipetrace hard-cases` prints
// which cases each arithmetic breaks; the tests require every case to hold for exact.
#pragma once
#include <string>
#include <vector>

#include "scene/scene.h"

namespace pt {

struct HardCaseResult {
  std::string id;        // short name, e.g. "watertight-fan"
  std::string property;  // what must hold, in words
  bool holds = false;
  std::string detail;    // numbers behind the verdict: counts of missing or doubled pixels, drift, ...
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

}  // namespace pt
