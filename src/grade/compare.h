// Comparing a submission's trace with the reference's, stage by stage (issue 5's grader).
//
// Each stage is checked in parts ("checks"), each tied to the equations it grades. A stage is
// compared only where its inputs agreed: a polygon that diverged anywhere upstream (culled
// differently, clipped differently, ...) is left out of every later stage, and so is every
// pixel such a polygon touched, and every pixel whose depth test diverged. One bug is then
// reported once, where it starts, and the scene's first divergence is the first one met in
// pipeline order, then draw order.
#pragma once
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "grade/folder.h"
#include "trace/recorder.h"

namespace pt::grade {

struct CheckInfo {
  const char* id;  // "clip.crossings"
  Stage stage;
  const char* title;  // what it compares, with the equation IDs
};
// Every check, in pipeline order.
const std::vector<CheckInfo>& all_checks();
const CheckInfo* find_check(const std::string& id);

// How close a number must be to the reference's: |got - expected| <= abs + rel * |expected|.
struct Tolerance {
  double abs = 0, rel = 0;
};
struct NamedTolerance {
  const char* key;  // how a course config names it: "geometry", "depth", "colour", "png", "exact"
  const char* quantity;
  Tolerance tol;
  const char* why;
};
// The tolerance of every quantity the grader compares, for the report and the README.
const std::vector<NamedTolerance>& tolerances();
// Tolerances a course config sets in place of the defaults, by key (grade/config.h checks the
// keys).
using ToleranceOverrides = std::map<std::string, Tolerance>;
// tolerances() with `overrides` in place.
std::vector<NamedTolerance> tolerances_in_force(const ToleranceOverrides& overrides);

// Pass: every item compared agreed. Fail: an item diverged, or the reference's trace holds items
// for this check and none of them could be compared (the submission's file was unreadable, or
// every such item diverged upstream): a part earns points only for what was compared. Skipped:
// the reference's trace holds nothing for this check (a property of the reference alone).
enum class Status { Pass, Fail, Skipped };
const char* to_string(Status s);

struct CheckResult {
  std::string id;
  Status status = Status::Skipped;
  std::string message;   // the first divergence (Fail), or why nothing was compared (Skipped)
  size_t compared = 0;   // items that agreed
  size_t failed = 0;     // items that diverged
  size_t exercised = 0;  // items the reference's trace holds for this check: 0, and nothing is owed
};

struct SceneResult {
  std::string name;
  // no comparison was possible (the submission crashed, the traces differ in scene, ...)
  std::string error;
  std::string output;               // the submission's own output (binary mode), bounded
  std::vector<CheckResult> checks;  // one per all_checks(), same order
  std::string first;  // the first divergence, one line; "" when everything compared agreed
  // Where the viewer shows it (web/app/js/hash.js): "#stage=raster&polygon=0&scanline=10", or ""
  std::string first_view;
  std::vector<std::string> notes;
  bool hidden = false;  // one of the hidden scenes (--hidden-scenes, or a course's hidden set)
};

// The viewer's address of a divergence: its stage, and the polygon, scanline or pixel that the
// message's opening ("raster: scanline 10 of polygon 0: ...") names; "" when it names no stage.
std::string view_address(const std::string& message);

// A scene whose every check fails with `error` (a crash, a timeout, a broken trace).
SceneResult failed_scene(const std::string& name, const std::string& error,
                         const std::string& output = "");

// Compares the submission's trace with the reference's (and the reference's with itself, for
// what each check owes: CheckResult::exercised). `scratch` is a folder of the grader's
// own, for private copies of the images. Throws std::runtime_error when the *reference* trace is
// unreadable (a grader problem); everything wrong with the submission's is in the result.
// Numbers are compared with `overrides` in place of the default tolerances.
SceneResult compare_traces(const TraceFolder& reference, const TraceFolder& submission,
                           const std::string& name, const std::string& scratch,
                           const ToleranceOverrides& overrides = {});

// A hidden scene's result as students may see it: which parts agree and which diverge, where the
// scene failed outright (a crash, a timeout), but no numbers, no records, no notes and none of
// the submission's output (a submitted build could print the scene it was given).
void hide_details(SceneResult& r);

}  // namespace pt::grade
