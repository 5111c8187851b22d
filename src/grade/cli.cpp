#include "grade/cli.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "grade/config.h"
#include "grade/coverage.h"
#include "grade/gen.h"
#include "grade/report.h"
#include "grade/run.h"
#include "scene/scene.h"

namespace pt::grade {

namespace fs = std::filesystem;

struct Commands {
  CLI::App* grade = nullptr;
  CLI::App* gen = nullptr;
  CLI::App* config = nullptr;
  CLI::App* config_default = nullptr;
  CLI::App* config_check = nullptr;
  CLI::App* config_student = nullptr;
  // grade
  std::string reference, submission, scenes, hidden, binary, work, keep, run_as, stage,
      format = "text", out, config_file;
  bool show_hidden = false, batch = false;
  std::string build_log, also_text, also_json, also_gradescope, also_junit;
  double timeout = 30, min_score = -1;
  // gen
  uint64_t seed = 0;
  std::string difficulty = "medium", gen_out;
  int count = 0;
  // config
  std::string config_out, checked, checked_stage;
};

void CommandsDeleter::operator()(Commands* c) const { delete c; }

CommandsPtr add_commands(CLI::App& app) {
  CommandsPtr c(new Commands);
  auto* g = c->grade = app.add_subcommand(
      "grade",
      "compare a submission's trace with the reference's, stage by stage, and report the first divergence and a score");
  g->add_option("--reference", c->reference, "the reference's trace folder (with --submission)");
  g->add_option("--submission", c->submission, "the submission's trace folder (with --reference)");
  g->add_option(
      "--scenes", c->scenes,
      "a folder of scenes (*.json), or one scene: trace each with the reference here and with --submission-binary");
  g->add_option(
      "--hidden-scenes", c->hidden,
      "a folder of hidden scenes (or one), graded like --scenes: named hidden-1, hidden-2, ... and "
      "reported without their numbers, records or the submission's output");
  g->add_flag("--show-hidden-details", c->show_hidden,
              "report hidden scenes' divergences in full, as visible scenes' are");
  g->add_option("--submission-binary", c->binary,
                "the submission's pipetrace (built with its stage swapped in), run on every scene");
  g->add_option("--timeout", c->timeout, "seconds the submission may take per scene (default 30)");
  g->add_option("--work", c->work,
                "where the scratch folder goes (default: the system's temporary folder)");
  g->add_option("--keep", c->keep, "keep both traces of every scene in this folder");
  g->add_flag(
      "--batch", c->batch,
      "run the submission once for all scenes (trace --batch), with the timeout times the scenes; a scene it leaves "
      "no finished trace for runs again alone");
  g->add_option(
      "--run-as", c->run_as,
      "a grader running as root runs the submission as this user (default nobody); not root, it runs as the grader's user");
  g->add_option("--stage,--assignment", c->stage,
                "the stage graded: its assignment's parts, points, tolerances and scene sets "
                "(default: every stage's parts, or the config's one assignment)")
      ->check(CLI::IsMember({"cull", "clip", "screen", "raster", "depth", "shade"}));
  g->add_option(
      "--config", c->config_file,
      "the course config (JSON, see `pipetrace config default`): points, partial credit, scene sets, "
      "tolerances, hidden tests' visibility (default: the built-in one)");
  g->add_option("--format", c->format, "text, json, gradescope (results.json) or junit (XML)")
      ->check(CLI::IsMember({"text", "json", "gradescope", "junit"}));
  g->add_option("-o,--out", c->out, "write the report into this file (default: standard output)");
  g->add_option("--min-score", c->min_score, "exit with code 2 when the score is below this");
  g->add_option("--text", c->also_text, "also write the report as text into this file");
  g->add_option("--json", c->also_json, "also write the report as JSON into this file");
  g->add_option("--gradescope", c->also_gradescope,
                "also write Gradescope's results.json into this file");
  g->add_option("--junit", c->also_junit, "also write JUnit XML into this file");
  g->add_option(
      "--build-log", c->build_log,
      "the submission did not build: report that (with --stage), quoting this compiler log");
  auto* n = c->gen = app.add_subcommand(
      "gen",
      "make a random scene of a given difficulty (the same for the same seed, on every machine)");
  n->add_option("--seed", c->seed, "the seed: a whole number")->required();
  n->add_option("--difficulty", c->difficulty, "easy, medium (default) or hard")
      ->check(CLI::IsMember({"easy", "medium", "hard"}));
  n->add_option("-o,--out", c->gen_out, "the scene file to write; with --count, a folder")
      ->required();
  n->add_option(
       "--count", c->count,
       "make this many scenes, seeds N, N+1, ..., into the folder -o as DIFFICULTY-SEED.json")
      ->check(CLI::Range(1, 10000));
  auto* k = c->config = app.add_subcommand(
      "config", "the course config that `grade --config` reads: write the default, or check one");
  k->require_subcommand(1);
  c->config_default = k->add_subcommand(
      "default",
      "write the built-in default config (today's points, no scene sets of its own) to start from");
  c->config_default->add_option("-o,--out", c->config_out,
                                "the file to write (default: standard output)");
  c->config_student = k->add_subcommand(
      "student",
      "write what a student kit carries of one assignment: its parts, points, partial credit and "
      "tolerances, without scene sets (pipetrace-kit-STAGE with -DPIPETRACE_KIT_COURSE)");
  c->config_student->add_option("file", c->checked, "the course config")->required();
  c->config_student->add_option("--assignment", c->checked_stage, "the assignment")
      ->required()
      ->check(CLI::IsMember({"cull", "clip", "screen", "raster", "depth", "shade"}));
  c->config_student->add_option("-o,--out", c->config_out,
                                "the file to write (default: standard output)");
  c->config_check = k->add_subcommand(
      "check",
      "validate a course config, make its scene sets and show how many scenes exercise each part");
  c->config_check->add_option("file", c->checked, "the course config")->required();
  c->config_check->add_option("--assignment", c->checked_stage, "only this assignment")
      ->check(CLI::IsMember({"cull", "clip", "screen", "raster", "depth", "shade"}));
  return c;
}

namespace {

void write_text(const std::string& path, const std::string& text) {
  if (path.empty()) {
    std::cout << text;
    return;
  }
  std::error_code ec;  // a new folder for the file is made, as -o folders are elsewhere
  if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir, ec);
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o << text;
  if (!o)
    throw InputError(path + ": cannot write this file" +
                     (ec ? ": " + ec.message() : std::string()) + "; choose another path with -o");
}

// A submission that did not compile: every part fails, with the compiler's first error and its log.
SceneResult build_failure(const std::string& log_path) {
  std::ifstream in(log_path, std::ios::binary);
  if (!in) throw InputError(log_path + ": cannot read the build log");
  std::string log(64 * 1024, '\0');
  in.read(log.data(), std::streamsize(log.size()));
  log.resize(size_t(in.gcount()));
  std::string first = "the submission did not build";
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);)
    if (line.find("error") != std::string::npos) {
      first += ": " + (line.size() > 300 ? line.substr(0, 300) + "..." : line);
      break;
    }
  if (log.size() > 8192) log = log.substr(0, 8192) + "\n[... cut]";
  return failed_scene("build", first, log);
}

void write_reports(const Commands& c, const Report& r) {
  auto text = [&]() { return to_text(r); };
  auto json = [&]() { return to_json(r).dump(2) + "\n"; };
  auto gs = [&]() { return to_gradescope(r).dump(2) + "\n"; };
  auto junit = [&]() { return to_junit(r); };
  if (c.format == "text")
    write_text(c.out, text());
  else if (c.format == "json")
    write_text(c.out, json());
  else if (c.format == "gradescope")
    write_text(c.out, gs());
  else
    write_text(c.out, junit());
  if (!c.also_text.empty()) write_text(c.also_text, text());
  if (!c.also_json.empty()) write_text(c.also_json, json());
  if (!c.also_gradescope.empty()) write_text(c.also_gradescope, gs());
  if (!c.also_junit.empty()) write_text(c.also_junit, junit());
}

// The assignment graded: --assignment's, or a course config's only one; with neither, none
// (every stage's parts count).
std::optional<Stage> graded_stage(const Commands& c, const Course& course) {
  if (!c.stage.empty()) return stage_from_name(c.stage);
  if (c.config_file.empty()) return std::nullopt;
  if (course.assignments.size() == 1) return course.assignments.front().stage;
  std::string names;
  for (const Assignment& a : course.assignments)
    names += std::string(names.empty() ? "" : ", ") + stage_name(a.stage);
  throw InputError(c.config_file + ": it holds several assignments (" + names +
                   "); say which is graded with --assignment STAGE");
}

// A scene set as graded: the command line's (which replaces the config's), or the config's,
// its generated scenes made in `dir`; and how messages name it.
struct GradedSet {
  std::vector<std::string> paths;
  std::string name;
};
GradedSet graded_set(const std::string& given, const char* option, const SceneSet* set,
                     const std::string& dir) {
  if (!given.empty()) return {{given}, std::string(option) + " " + given};
  if (!set) return {};
  return {materialise(*set, dir), set->where};
}

// The assignment's rule "unexercised": "refuse": each set graded must exercise every part.
void require_exercised(const Assignment* a, const GradedSet& set, const std::string& scratch) {
  if (a && a->unexercised == Unexercised::Refuse && !set.paths.empty())
    refuse_unexercised(*a, exercising_scenes(*a, set.paths, scratch), set.name);
}

std::vector<SceneResult> grade_with_binary(const Commands& c, const Assignment* a) {
  // the config's generated scenes, the reference's traces for the coverage check
  ScratchDir scratch(c.work);
  const GradedSet visible =
      graded_set(c.scenes, "--scenes", a ? &a->visible : nullptr, scratch.path + "/visible");
  const GradedSet hidden =
      graded_set(c.hidden, "--hidden-scenes", a ? &a->hidden : nullptr, scratch.path + "/hidden");
  if (visible.paths.empty() && hidden.paths.empty())
    throw InputError(
        "grade: --submission-binary goes with --scenes DIR (or a course config whose assignment has scene sets)");
  require_exercised(a, visible, scratch.path);
  require_exercised(a, hidden, scratch.path);
  BinaryOptions o;
  o.more_scenes = visible.paths, o.more_hidden = hidden.paths, o.show_hidden = c.show_hidden,
  o.binary = c.binary, o.timeout = c.timeout;
  o.work = c.work, o.keep = c.keep, o.run_as = c.run_as, o.batch = c.batch;
  if (a) o.tolerances = a->tolerances;
  return grade_binary(o);
}

SceneResult grade_with_folders(const Commands& c, const Assignment* a) {
  try {
    if (a && a->unexercised == Unexercised::Refuse) {
      std::vector<size_t> count(a->parts.size(), 0);
      add_exercised(*a, grade_folders(c.reference, c.reference, c.work), count);
      refuse_unexercised(*a, count, "--reference " + c.reference);
    }
    return grade_folders(c.reference, c.submission, c.work,
                         a ? a->tolerances : ToleranceOverrides{});
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw InputError(std::string("--reference: ") + e.what());
  }
}

int grade(const Commands& c) {
  const Course course = c.config_file.empty() ? default_course() : load_course(c.config_file);
  const std::optional<Stage> stage = graded_stage(c, course);
  const Assignment* a = stage ? &assignment_of(course, *stage) : nullptr;
  const bool folders = !c.reference.empty() || !c.submission.empty();
  const bool binary = !c.scenes.empty() || !c.binary.empty();
  if (!c.build_log.empty()) {
    if (folders || binary || !stage)
      throw InputError("grade --build-log: give --stage, and no traces or scenes");
    write_reports(c, make_report({build_failure(c.build_log)}, stage, course));
    return c.min_score > 0 ? 2 : 0;
  }
  if ((!c.run_as.empty() || c.batch) && !binary)
    throw InputError("grade: --run-as and --batch go with --scenes DIR --submission-binary PATH");
  if ((!c.hidden.empty() || c.show_hidden) && !binary)
    throw InputError(
        "grade: --hidden-scenes and --show-hidden-details go with --scenes DIR --submission-binary PATH");
  if (folders == binary)
    throw InputError(
        "grade: give either --reference DIR --submission DIR (two traces) or --scenes DIR --submission-binary PATH (run the submission)");
  if (folders && (c.reference.empty() || c.submission.empty()))
    throw InputError("grade: --reference and --submission go together");
  if (binary && c.binary.empty())
    throw InputError("grade: --scenes and --submission-binary go together");
  std::vector<SceneResult> scenes;
  if (folders)
    scenes.push_back(grade_with_folders(c, a));
  else
    scenes = grade_with_binary(c, a);
  const Report r = make_report(std::move(scenes), stage, course);
  write_reports(c, r);
  if (!c.out.empty())
    std::printf("grade: %g / %g, written to %s\n", r.score, r.max_score, c.out.c_str());
  return r.score + 1e-9 < c.min_score ? 2 : 0;
}

int config(const Commands& c) {
  if (c.config_default->parsed()) {
    write_text(c.config_out, default_config_text());
    if (!c.config_out.empty())
      std::printf("config: the default written to %s\n", c.config_out.c_str());
    return 0;
  }
  const Course course = load_course(c.checked);
  if (c.config_student->parsed()) {
    write_text(c.config_out,
               student_config_text(assignment_of(course, *stage_from_name(c.checked_stage))));
    return 0;
  }
  std::optional<Stage> stage;
  if (!c.checked_stage.empty())
    stage = stage_from_name(c.checked_stage), (void)assignment_of(course, *stage);
  ScratchDir scratch("");
  std::cout << check_course(course, stage, scratch.path);
  return 0;
}

int gen(const Commands& c) {
  const Difficulty d = *difficulty_from(c.difficulty);
  if (c.count == 0) {
    write_text(c.gen_out, scene_text(c.seed, d));
    std::printf("scene: %s (%s, seed %llu)\n", c.gen_out.c_str(), to_string(d),
                (unsigned long long)c.seed);
    return 0;
  }
  std::error_code ec;
  fs::create_directories(c.gen_out, ec);
  if (!fs::is_directory(c.gen_out, ec))
    throw InputError(c.gen_out + ": cannot make this folder for the scenes");
  for (int k = 0; k < c.count; ++k) {
    const uint64_t seed = c.seed + uint64_t(k);
    write_text(c.gen_out + "/" + scene_file_name(seed, d), scene_text(seed, d));
  }
  std::printf("scenes: %s/%s-*.json (%d, seeds %llu to %llu)\n", c.gen_out.c_str(), to_string(d),
              c.count, (unsigned long long)c.seed,
              (unsigned long long)(c.seed + uint64_t(c.count) - 1));
  return 0;
}

}  // namespace

std::optional<int> run_commands(const Commands& c) {
  if (!c.grade->parsed() && !c.gen->parsed() && !c.config->parsed()) return std::nullopt;
  try {
    if (c.config->parsed()) return config(c);
    return c.grade->parsed() ? grade(c) : gen(c);
  } catch (const InputError& e) {
    std::cerr << "pipetrace: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "pipetrace: error: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace pt::grade
