// The course config (issue 16): the default config is today's grading, written out and read
// back it grades the same; bad configs are refused naming the file, the JSON path and the fix;
// partial credit and the hidden tests' visibility, scored by hand; a scene set that cannot
// exercise a part is refused.
#include <doctest/doctest.h>

#include <fstream>

#include "cli_helpers.h"
#include "grade/config.h"
#include "grade/coverage.h"
#include "grade/report.h"
#include "grade/run.h"
#include "scene/scene.h"

using namespace pt;
using namespace pt::grade;
using oj = nlohmann::ordered_json;

namespace {

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A scene result in which only clip.crossings was compared: agreeing or not.
SceneResult crossings_scene(const std::string& name, bool agrees, bool hidden = false) {
  SceneResult s = failed_scene(name, "-");
  s.error.clear(), s.first.clear();
  for (CheckResult& c : s.checks)
    c = {c.id, Status::Skipped, "nothing of this kind in the scene", 0, 0, 0};
  for (CheckResult& c : s.checks)
    if (c.id == "clip.crossings")
      c = {c.id,
           agrees ? Status::Pass : Status::Fail,
           agrees ? "" : "clip: polygon 0 diverges",
           1,
           agrees ? 0u : 1u,
           1};
  s.hidden = hidden;
  return s;
}

// A course of one clip part, clip.crossings, worth 4 points.
Course crossings_course(const std::string& credit, const std::string& visibility = "visible") {
  return parse_course(R"({"pipetrace_course": 1, "assignments": {"clip": {
      "parts": {"clip.crossings": {"points": 4, "partial_credit": ")" +
                          credit + R"("}},
      "hidden": {"visibility": ")" +
                          visibility + R"("}}}})",
                      "course.json", ".");
}

std::string refusal(const std::string& text, const std::string& base = ".") {
  try {
    parse_course(text, "course.json", base);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// A course text with `assignment` as its clip assignment.
std::string clip_course(const std::string& assignment) {
  return R"({"pipetrace_course": 1, "assignments": {"clip": )" + assignment + "}}";
}

// A triangle inside the view volume (x, y within +-1/3 of ze = 3, against h / D = 1): trivially
// accepted, so nothing of it crosses a plane.
const char* kInsideTriangle = R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
    "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})";

}  // namespace

TEST_CASE(
    "grade: config: the default config is today's rubric, and written out and read back it makes the same reports") {
  const Assignment& clip = assignment_of(default_course(), Stage::Clip);
  REQUIRE(clip.parts.size() == 5);
  CHECK(clip.parts[2].check == "clip.crossings");
  CHECK(clip.parts[2].points == 4);
  CHECK(clip.parts[2].credit == Credit::Fraction);
  CHECK(clip.unexercised == Unexercised::FullMarks);
  CHECK(clip.tolerances.empty());
  CHECK(default_course().assignments.size() == 6);

  Scratch s("grade-config-default");
  const Run w = pipetrace("config default -o " + quote(s / "course.json"), s);
  REQUIRE(w.code == 0);
  const Course read = load_course(s / "course.json");
  // Three clip scenes (2 of 3 agree on crossings), one of them hidden.
  std::vector<SceneResult> scenes = {crossings_scene("a", true), crossings_scene("b", false),
                                     crossings_scene("c", true, true)};
  for (std::optional<Stage> stage : {std::optional<Stage>(Stage::Clip), std::optional<Stage>()}) {
    const Report a = make_report(scenes, stage), b = make_report(scenes, stage, read);
    CHECK(to_text(a) == to_text(b));
    CHECK(to_json(a) == to_json(b));
    CHECK(to_gradescope(a) == to_gradescope(b));
    CHECK(to_junit(a) == to_junit(b));
  }
  // Today's rule, worked by hand: crossings 4 * 2/3, the four other parts unexercised (full marks).
  CHECK(make_report(scenes, Stage::Clip, read).score == doctest::Approx(6 + 8.0 / 3));

  // And through the command line: the same grade, with and without the written-out config.
  write_file(s / "one.json", kInsideTriangle);
  const std::string args = "grade --scenes " + quote(s / "one.json") + " --submission-binary " +
                           quote(kBinary) + " --stage clip --format json";
  const Run without = pipetrace(args, s),
            with = pipetrace(args + " --config " + quote(s / "course.json"), s);
  CHECK(without.code == 0);
  CHECK(with.code == 0);
  CHECK(without.out == with.out);
}

TEST_CASE("grade: config: a part's partial credit, worked by hand") {
  // clip.crossings is worth 4; 3 of 4 scenes agree.
  const std::vector<SceneResult> scenes = {crossings_scene("a", true), crossings_scene("b", true),
                                           crossings_scene("c", false), crossings_scene("d", true)};
  // 4 * 3/4
  CHECK(make_report(scenes, Stage::Clip, crossings_course("fraction")).score == doctest::Approx(3));
  const Report none = make_report(scenes, Stage::Clip, crossings_course("all_or_nothing"));
  CHECK(none.score == 0);
  CHECK(none.max_score == 4);
  CHECK(none.tests[0].output.find("all or nothing: 3 of 4 scenes agree, so 0") !=
        std::string::npos);
  const std::vector<SceneResult> all = {crossings_scene("a", true), crossings_scene("b", true)};
  CHECK(make_report(all, Stage::Clip, crossings_course("all_or_nothing")).score == 4);
}

TEST_CASE(
    "grade: config: hidden scenes' tests carry the config's visibility, their points shared by scene") {
  // 4 points over 4 exercising scenes: 3 visible (2 agree), 1 hidden (diverges). The visible
  // test is worth 4 * 3/4 = 3 and earns 4 * 2/4 = 2; the hidden one is worth 1 and earns 0.
  const std::vector<SceneResult> scenes = {crossings_scene("a", true), crossings_scene("b", false),
                                           crossings_scene("c", true),
                                           crossings_scene("hidden-1", false, true)};
  const Report r = make_report(scenes, Stage::Clip, crossings_course("fraction", "after_due_date"));
  CHECK(r.score == doctest::Approx(2));
  CHECK(r.max_score == doctest::Approx(4));
  const oj gs = to_gradescope(r);
  REQUIRE(gs["tests"].size() == 2);
  CHECK(gs["tests"][0]["visibility"] == "visible");
  CHECK(gs["tests"][0]["max_score"].get<double>() == doctest::Approx(3));
  CHECK(gs["tests"][0]["score"].get<double>() == doctest::Approx(2));
  CHECK(gs["tests"][1]["visibility"] == "after_due_date");
  CHECK(gs["tests"][1]["max_score"].get<double>() == doctest::Approx(1));
  CHECK(gs["tests"][1]["score"] == 0);
  CHECK(gs["tests"][1]["name"].get<std::string>().find("(hidden scenes)") != std::string::npos);
  // The summary everyone sees leaves the hidden scene out.
  CHECK(gs["output"].get<std::string>().find("hidden-1") == std::string::npos);
  CHECK(gs["output"].get<std::string>().find(
            "1 hidden scenes: in the hidden scenes' tests (after_due_date)") != std::string::npos);
  // All or nothing is per test: the visible scenes' share is lost with b, the hidden one's with
  // hidden-1.
  CHECK(make_report(scenes, Stage::Clip, crossings_course("all_or_nothing", "hidden")).score == 0);
  const std::vector<SceneResult> visible_ok = {crossings_scene("a", true),
                                               crossings_scene("hidden-1", false, true)};
  CHECK(make_report(visible_ok, Stage::Clip, crossings_course("all_or_nothing", "hidden")).score ==
        doctest::Approx(2));
  // "visible": one test over every scene, as without a config.
  CHECK(to_gradescope(make_report(scenes, Stage::Clip, crossings_course("fraction")))["tests"]
            .size() == 1);
}

TEST_CASE("grade: config: a bad config is refused naming the file, the JSON path and the fix") {
  const std::string part = R"({"parts": {"clip.crossings": {"points": 4}}})";
  CHECK(
      refusal(clip_course(R"({"parts": {"clip.crossings": {"points": "four"}}})")) ==
      "course.json: assignments.clip.parts[\"clip.crossings\"].points: expected a number >= 0, got \"four\"");
  CHECK(
      refusal(clip_course(R"({"parts": {"clip.crosings": {"points": 4}}})")) ==
      "course.json: assignments.clip.parts[\"clip.crosings\"]: no such part; the parts of clip are clip.project, clip.trivial, "
      "clip.crossings, clip.attributes, clip.output");
  CHECK(refusal(clip_course(R"({"parts": {"cull.normal": {"points": 4}}})"))
            .find("a part of the cull assignment, not of clip") != std::string::npos);
  CHECK(
      refusal(
          clip_course(R"({"parts": {"clip.output": {"points": 3, "partial_credit": "half"}}})")) ==
      "course.json: assignments.clip.parts[\"clip.output\"].partial_credit: expected one of \"fraction\", \"all_or_nothing\", got \"half\"");
  CHECK(refusal(clip_course(R"({"parts": {}})")).find("expected at least one part") !=
        std::string::npos);
  CHECK(
      refusal(clip_course(
          R"({"parts": {"clip.output": {"points": 3}}, "tolerances": {"geometri": {"abs": 1e-6}}})")) ==
      "course.json: assignments.clip.tolerances.geometri: unknown key; the keys here are geometry, depth, colour, png, exact "
      "(lessons/assignments/README.md, \"The course config\")");
  CHECK(
      refusal(
          clip_course(
              R"({"parts": {"clip.output": {"points": 3}}, "tolerances": {"exact": {"abs": 1}}})"))
          .find("cannot be changed") != std::string::npos);
  CHECK(
      refusal(clip_course(
          R"({"parts": {"clip.output": {"points": 3}}, "tolerances": {"png": {"abs": 2, "rel": 0.1}}})")) ==
      "course.json: assignments.clip.tolerances.png.rel: unknown key; the keys here are abs (lessons/assignments/README.md, \"The course config\")");
  CHECK(
      refusal(clip_course(
          R"({"parts": {"clip.output": {"points": 3}}, "hidden": {"visibility": "later"}})")) ==
      "course.json: assignments.clip.hidden.visibility: expected one of \"visible\", \"after_due_date\", \"after_published\", \"hidden\", got \"later\"");
  CHECK(
      refusal(
          clip_course(
              R"({"parts": {"clip.output": {"points": 3}}, "visible": {"visibility": "hidden"}})"))
          .find("visible.visibility: unknown key") != std::string::npos);
  CHECK(
      refusal(clip_course(
          R"({"parts": {"clip.output": {"points": 3}}, "visible": {"generate": [{"seed": 1, "count": 0, "difficulty": "hard"}]}})")) ==
      "course.json: assignments.clip.visible.generate[0].count: expected a whole number from 1 to 1000, got 0");
  CHECK(
      refusal(
          clip_course(
              R"({"parts": {"clip.output": {"points": 3}}, "visible": {"generate": [{"seed": 1, "count": 3, "difficulty": "hard"},
        {"seed": 3, "difficulty": "hard"}]}})"))
          .find(
              "visible.generate[1]: its seeds overlap those of assignments.clip.visible.generate[0]") !=
      std::string::npos);
  // A hidden scene the visible set also makes, by seed and difficulty, or names, by file.
  CHECK(
      refusal(clip_course(
          R"({"parts": {"clip.output": {"points": 3}}, "visible": {"generate": [{"seed": 10, "count": 3, "difficulty": "hard"}]},
        "hidden": {"generate": [{"seed": 1, "count": 5, "difficulty": "medium"}, {"seed": 12, "difficulty": "hard"}]}})")) ==
      "course.json: assignments.clip.hidden.generate[1]: its seeds overlap those of a visible generator (the same seed makes the same scene, "
      "which the students then see): choose hidden seeds apart from the visible ones");
  {
    Scratch d("grade-config-shared");
    std::ofstream(d / "a.json") << "{}";
    CHECK(
        refusal(
            clip_course(
                R"({"parts": {"clip.output": {"points": 3}}, "visible": {"files": ["a.json"]}, "hidden": {"files": ["./a.json"]}})"),
            d.str()) ==
        "course.json: assignments.clip.hidden.files[0]: holds a.json, which is also in the visible set, so the students see it: keep hidden scenes apart");
    // A hidden file inside a visible folder is the same scene too.
    fs::create_directories(d / "visible");
    std::ofstream(d / "visible/b.json") << "{}";
    CHECK(
        refusal(
            clip_course(
                R"({"parts": {"clip.output": {"points": 3}}, "visible": {"files": ["visible"]}, "hidden": {"files": ["visible/b.json"]}})"),
            d.str()) ==
        "course.json: assignments.clip.hidden.files[0]: holds b.json, which is also in the visible set, so the students see it: keep hidden scenes apart");
  }
  CHECK(
      refusal(clip_course(
          R"({"parts": {"clip.output": {"points": 3}}, "visible": {"generate": [{"seed": 1, "count": 1000, "difficulty": "hard"}]},
        "hidden": {"generate": [{"seed": 5000, "count": 2, "difficulty": "hard"}]}})")) ==
      "course.json: assignments.clip: 1002 scenes in all, more than the 1000 the grader grades: use fewer");
  CHECK(refusal(clip_course(R"({"parts": {"clip.output": {"points": 1e308}}})"))
            .find("clip.output\"].points: expected at most 1000 points") != std::string::npos);
  CHECK(
      refusal(
          clip_course(
              R"({"parts": {"clip.output": {"points": 3}}, "visible": {"files": ["nowhere.json"]}})"))
          .find("course.json: assignments.clip.visible.files[0]: no such scene file or folder") ==
      0);
  CHECK(refusal(R"({"pipetrace_course": 1, "assignments": {"world": {}}})")
            .find("course.json: assignments.world: unknown key") == 0);
  CHECK(refusal(R"({"assignments": {}})").find("expected \"pipetrace_course\": 1") !=
        std::string::npos);
  CHECK(refusal("{\n  \"pipetrace_course\": 1,\n  oops\n}")
            .find("course.json: not valid JSON at line 3, column 3") == 0);
  // Comments are allowed, and a part may leave its partial credit out (fraction).
  CHECK(refusal("// a course\n" + clip_course(part)) == "(accepted)");
  // Grading an assignment the course does not hold.
  const Course c = parse_course(clip_course(part), "course.json", ".");
  CHECK_THROWS_WITH_AS(
      assignment_of(c, Stage::Cull),
      "course.json: assignments has no \"cull\" (it has clip); add it, or grade one of those with --assignment",
      InputError);
}

TEST_CASE(
    "grade: config: a scene set that cannot exercise a part is refused, saying which part, which set and how to fix it") {
  Scratch s("grade-config-coverage");
  write_file(s / "inside.json", kInsideTriangle);
  write_file(s / "course.json", clip_course(R"({
      "parts": {"clip.project": {"points": 1}, "clip.crossings": {"points": 4}},
      "visible": {"files": ["inside.json"]}})"));
  const Course c = load_course(s / "course.json");
  const Assignment& a = assignment_of(c, Stage::Clip);
  // The triangle's corners are projected (clip.project), and none crosses a plane.
  const std::vector<size_t> count = exercising_scenes(a, {s / "inside.json"}, s.str());
  CHECK(count == std::vector<size_t>{1, 0});
  const Run r = pipetrace(
      "grade --config " + quote(s / "course.json") + " --submission-binary " + quote(kBinary), s);
  CHECK(r.code == 1);
  CHECK(r.err.find(
            s / "course.json" +
            ": assignments.clip.visible: no scene of this set exercises clip.crossings (E13: ") !=
        std::string::npos);
  CHECK(r.err.find("difficulty \"hard\"") != std::string::npos);
  CHECK(r.err.find("or remove \"clip.crossings\" from " + s / "course.json" +
                   ": assignments.clip.parts") != std::string::npos);
  // Scenes given on the command line are held to the same rule, named by their option.
  const Run cl = pipetrace("grade --config " + quote(s / "course.json") + " --scenes " +
                               quote(s / "inside.json") + " --submission-binary " + quote(kBinary),
                           s);
  CHECK(cl.code == 1);
  CHECK(cl.err.find("--scenes " + s / "inside.json" +
                    ": no scene of this set exercises clip.crossings") != std::string::npos);
  // So are two trace folders: the reference's is traced, and read off as it is.
  reference_trace(s / "inside.json", s / "ref");
  const Run folders = pipetrace("grade --config " + quote(s / "course.json") + " --reference " +
                                    quote(s / "ref") + " --submission " + quote(s / "ref"),
                                s);
  CHECK(folders.code == 1);
  CHECK(folders.err.find("--reference " + s / "ref" +
                         ": no scene of this set exercises clip.crossings") != std::string::npos);
  // And `config check` refuses it the same way, before any submission is graded.
  const Run checked = pipetrace("config check " + quote(s / "course.json"), s);
  CHECK(checked.code == 1);
  CHECK(
      checked.err.find("assignments.clip.visible: no scene of this set exercises clip.crossings") !=
      std::string::npos);
  // A folder of scenes in "files", with a generated hard scene beside it: both parts exercised.
  fs::create_directories(s / "scenes");
  write_file(s / "scenes/inside.json", kInsideTriangle);
  write_file(s / "mixed.json", clip_course(R"({
      "parts": {"clip.project": {"points": 1}, "clip.crossings": {"points": 4}},
      "visible": {"files": ["scenes"], "generate": [{"seed": 1, "difficulty": "hard"}]}})"));
  const Run mixed = pipetrace("config check " + quote(s / "mixed.json"), s);
  CHECK(mixed.code == 0);
  CHECK(
      mixed.out.find(
          "clip.crossings         4  fraction        exercised by 1 of 2 visible, 0 of 0 hidden scenes") !=
      std::string::npos);
  // With "unexercised": "full_marks" the part gets its points, as without a config.
  write_file(s / "lenient.json", clip_course(R"({
      "parts": {"clip.project": {"points": 1}, "clip.crossings": {"points": 4}},
      "visible": {"files": ["inside.json"]}, "unexercised": "full_marks"})"));
  const Run ok = pipetrace(
      "grade --config " + quote(s / "lenient.json") + " --submission-binary " + quote(kBinary), s);
  CHECK(ok.code == 0);
  CHECK(ok.out.find("score: 5 / 5") != std::string::npos);
}

TEST_CASE(
    "grade: config: the example course config is valid and its scene sets exercise every part") {
  const std::string file =
      std::string(PIPETRACE_SOURCE_DIR) + "/lessons/assignments/course.example.json";
  const Course c = load_course(file);
  Scratch s("grade-config-example");
  // throws if a part is left unexercised
  const std::string text = check_course(c, std::nullopt, s.str());
  CHECK(
      text.find(
          "clip.crossings         4  all_or_nothing  exercised by 3 of 3 visible, 3 of 3 hidden scenes") !=
      std::string::npos);
}

TEST_CASE(
    "grade: config: what a student kit carries of an assignment is its scoring, read back the same, and none of its scenes") {
  const Course c = parse_course(
      clip_course(
          R"({"parts": {"clip.crossings": {"points": 4, "partial_credit": "all_or_nothing"}, "clip.output": {"points": 2.5}},
      "visible": {"generate": [{"seed": 31, "difficulty": "hard"}]}, "hidden": {"generate": [{"seed": 4242, "count": 2, "difficulty": "hard"}]},
      "tolerances": {"geometry": {"abs": 2e-8, "rel": 1e-8}, "png": {"abs": 2}}, "unexercised": "full_marks"})"),
      "course.json", ".");
  const std::string text = student_config_text(assignment_of(c, Stage::Clip));
  CHECK(text.find("4242") == std::string::npos);
  CHECK(text.find("generate") == std::string::npos);
  const Course kit = parse_course(text, "kit.json", ".");
  const Assignment& a = assignment_of(kit, Stage::Clip);
  REQUIRE(a.parts.size() == 2);
  CHECK(a.parts[0].check == "clip.crossings");
  CHECK(a.parts[0].points == 4);
  CHECK(a.parts[0].credit == Credit::AllOrNothing);
  CHECK(a.parts[1].check == "clip.output");
  CHECK(a.parts[1].points == 2.5);
  CHECK(a.parts[1].credit == Credit::Fraction);
  CHECK(a.visible.empty());
  CHECK(a.hidden.empty());
  CHECK(a.unexercised == Unexercised::FullMarks);
  REQUIRE(a.tolerances.count("geometry") == 1);
  CHECK(a.tolerances.at("geometry").abs == 2e-8);
  CHECK(a.tolerances.at("geometry").rel == 1e-8);
  CHECK(a.tolerances.at("png").abs == 2);
}
