// The instructor's course config (issue 16): per assignment, the parts and their points, how a
// part gives partial credit, the visible and hidden scene sets, the tolerances that differ from
// the defaults, what hidden tests show, and whether a part the scenes never exercise is refused.
// The grader's own default is such a config too (default_config_text(), parsed like a file):
// `pipetrace config default` writes it out. lessons/assignments/README.md documents the keys.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "grade/compare.h"
#include "grade/gen.h"

namespace pt::grade {

// fraction: the points times the share of the exercising scenes that agree (E.g. 4 points, 3 of
// 4 scenes: 3). all_or_nothing: the points only if every exercising scene agrees.
enum class Credit { Fraction, AllOrNothing };
// Gradescope's test visibility, for the hidden scenes' tests.
enum class Visibility { Visible, AfterDueDate, AfterPublished, Hidden };
// A part that a scene set leaves unexercised: refuse the config (saying how to fix it), or give
// its points (today's rule, for scenes brought on the command line).
enum class Unexercised { Refuse, FullMarks };
const char* to_string(Credit c);
const char* to_string(Visibility v);

struct RubricItem {   // one part of an assignment
  std::string check;  // "clip.crossings"
  double points = 0;
  Credit credit = Credit::Fraction;
};

struct Generator {  // `pipetrace gen --seed S --count K --difficulty D`
  uint64_t seed = 0;
  int count = 1;
  Difficulty difficulty = Difficulty::Medium;
};

struct SceneSet {
  std::string where;  // how messages name it: "course.json: assignments.clip.hidden"
  std::vector<Generator> generate;
  // scene files or folders of them, resolved against the config's folder
  std::vector<std::string> files;
  Visibility visibility = Visibility::Visible;  // the hidden set's tests on Gradescope
  bool empty() const { return generate.empty() && files.empty(); }
};

struct Assignment {
  Stage stage = Stage::Cull;
  std::string where;  // "course.json: assignments.clip"
  std::vector<RubricItem> parts;
  SceneSet visible, hidden;
  ToleranceOverrides tolerances;
  Unexercised unexercised = Unexercised::Refuse;
};

struct Course {
  std::string file;                     // "course.json", or "the built-in default config"
  std::vector<Assignment> assignments;  // in the file's order
  const Assignment* find(Stage s) const;
};

// The config the grader uses without --config: today's rubric (out of 10 per assignment, as the
// assignments' READMEs state), no scene sets of its own, the default tolerances.
const char* default_config_text();
const Course& default_course();

// Throws InputError naming the file, the JSON path of the bad value and the fix. `base_dir`
// resolves relative scene paths. JSON with // and /* */ comments is accepted.
Course parse_course(const std::string& text, const std::string& file, const std::string& base_dir);
Course load_course(const std::string& path);

// What of assignment `a` a student kit carries (its Classroom workflow and grade.sh score with
// it): its parts, their points and partial credit, its tolerances, what an unexercised part
// gets; no scene set (the kit grades on scenes of its own, and the hidden ones are the staff's).
std::string student_config_text(const Assignment& a);

// The assignment on stage s, or an InputError saying which assignments the course has.
const Assignment& assignment_of(const Course& c, Stage s);

// Writes the set's generated scenes into `dir` (as `gen --count` names them) and returns every
// path of the set: `dir`'s scenes and the set's files. Empty for an empty set.
std::vector<std::string> materialise(const SceneSet& set, const std::string& dir);

}  // namespace pt::grade
