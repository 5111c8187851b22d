// The grade: points per check (each assignment's rubric), and the four ways of writing it out:
// text for people, JSON, Gradescope's results.json and JUnit XML.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "grade/compare.h"

namespace pt::grade {

struct RubricItem {
  const char* check;
  double points;
};
// The rubric of the assignment on stage s (cull, clip, screen, raster, depth or shade): what each
// part is worth, out of 10. The assignments' READMEs list the same numbers.
const std::vector<RubricItem>& rubric(Stage s);
bool swappable(Stage s);

struct TestResult {  // one rubric item over every scene
  std::string check, name;
  double score = 0, max_score = 0;
  size_t passed = 0, applicable = 0;  // scenes
  std::string output;                 // per scene: its first divergence for this part
};

struct Report {
  std::optional<Stage> stage;  // the graded stage; none: every stage's rubric counts
  std::vector<SceneResult> scenes;
  std::vector<TestResult> tests;
  double score = 0, max_score = 0;
};

// Scores the scenes: a part's points times the fraction of the scenes that exercise it (its
// check compared something, or the scene failed outright) in which it agreed. A part no scene
// exercises gets its points, and says so.
Report make_report(std::vector<SceneResult> scenes, std::optional<Stage> stage);

// The tolerances, one per line, as every text report ends (and lessons/assignments/README.md quotes).
std::string tolerances_text();

std::string to_text(const Report& r);
ojson to_json(const Report& r);
ojson to_gradescope(const Report& r);
std::string to_junit(const Report& r);

}  // namespace pt::grade
