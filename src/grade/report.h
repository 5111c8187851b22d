// The grade: points per check (each assignment's rubric), and the four ways of writing it out:
// text for people, JSON, Gradescope's results.json and JUnit XML.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "grade/compare.h"
#include "grade/config.h"

namespace pt::grade {

// The parts of the assignment on stage s (cull, clip, screen, raster, depth or shade) in the
// default config, with their points out of 10. The assignments' READMEs list the same numbers.
const std::vector<RubricItem>& rubric(Stage s);

struct TestResult {  // one rubric item over every scene (or over the visible or the hidden ones)
  std::string check, name;
  // "", or "visible scenes" / "hidden scenes" when the hidden ones have tests of their own
  std::string set;
  Visibility visibility = Visibility::Visible;
  double score = 0, max_score = 0;
  size_t passed = 0, applicable = 0;  // scenes
  std::string output;                 // per scene: its first divergence for this part
};

struct Report {
  std::optional<Stage> stage;  // the graded stage; none: every stage's rubric counts
  std::vector<SceneResult> scenes;
  std::vector<TestResult> tests;
  double score = 0, max_score = 0;
  std::vector<NamedTolerance> tolerances = grade::tolerances();  // in force
  Visibility hidden_visibility = Visibility::Visible;            // the hidden scenes' tests'
};

// Scores the scenes by `course`: each part of the graded assignment (every assignment's, with
// no stage) shares its points among the scenes that exercise it (its check compared something,
// or the scene failed outright): "fraction" gives the share of them that agree, "all_or_nothing"
// everything or nothing. A part no scene exercises gets its points, and says so. When the
// assignment's hidden scenes are not "visible", each part is two tests, one per set, its points
// split by the number of exercising scenes in each (so the most a part can give is the same),
// each half scored on its own scenes (all_or_nothing too: the visible half must not give away a
// hidden scene's result).
Report make_report(std::vector<SceneResult> scenes, std::optional<Stage> stage,
                   const Course& course = default_course());

// The tolerances, one per line, as every text report ends (and lessons/assignments/README.md
// quotes).
std::string tolerances_text(const std::vector<NamedTolerance>& in_force = tolerances());

std::string to_text(const Report& r);
ojson to_json(const Report& r);
ojson to_gradescope(const Report& r);
std::string to_junit(const Report& r);

}  // namespace pt::grade
