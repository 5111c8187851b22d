// Diagnoses (issue 16): where a first divergence's numbers say more than "expected X, got Y",
// a sentence that says what they say, citing the equation ("|N| = 0.990: E22 normalises the
// interpolated normal before E24").
//
// Each diagnosis is a rule: a predicate on the reference's and the submission's values at the
// divergence, and a sentence. The rules are tried in order and the first that holds speaks. A
// rule holds only where the numbers leave no doubt (a vector exactly turned round, a pixel
// centre exactly on an edge, a value E26 gives where E18 is due): a diagnosis must never be
// wrong, so when no rule is sure, nothing is said. Everything here comes from the submission's
// trace too: every value is read as untrusted (a missing or mistyped field makes a rule not hold).
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "grade/folder.h"

namespace pt::grade {

// What the grader saw where a check diverged.
struct Divergence {
  std::string check;  // "clip.crossings"
  // the field that differs, as the message names it: "t", "clip[0]", "lights[0].L"
  std::string path;
  const ojson* expected = nullptr;  // the reference's value there
  const ojson* got = nullptr;       // the submission's
  // The records `path` is read in (a cull record, a crossing, a corner, a span, a fragment, a
  // shade record): some rules need a neighbouring field.
  const ojson* ref = nullptr;
  const ojson* sub = nullptr;
  // What some checks' rules need besides:
  int width = 0, height = 0;  // screen.viewport: the image (E15)
  // clip.crossings: the polygon before this plane (E13's P0, P1), where both traces agree on it
  // corner by corner
  const ojson* before = nullptr;
  // raster.coverage: the pixels, as intervals
  std::vector<std::pair<int64_t, int64_t>> missing, extra;
  // depth.z: the reference's span the fragment is on (06-raster.json)
  const ojson* span = nullptr;
  // depth.z: (F - D) / F, from E10's P (P[3][2] / P[2][2]); 0 when unknown
  double far_ratio = 0;
  std::string depth_format;  // depth.z: 07-depth.json's "format" (float32, unorm16, unorm24)
  bool depth_test = true;    // depth.test: the reference applied E19 (not E18 alone)
  // cull.verdict: polygons compared, and those whose verdict is the opposite
  size_t polygons = 0, inverted = 0;
};

struct Diagnosis {
  std::string rule;  // "" when no rule holds
  std::string text;  // the sentence
};

struct DiagnosisRule {
  const char* check;  // the check it speaks for
  const char* name;   // "clip.t-from-outside-end"
  bool (*holds)(const Divergence&);
  std::string (*says)(const Divergence&);
};
// Every rule, in the order they are tried.
const std::vector<DiagnosisRule>& diagnosis_rules();

// The first rule for d.check that holds, or an empty Diagnosis.
Diagnosis diagnose(const Divergence& d);

// `message`, and the diagnosis after it when there is one: "message — sentence".
std::string with_diagnosis(const std::string& message, const Divergence& d);

}  // namespace pt::grade
