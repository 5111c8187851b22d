#include "grade/run.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "grade/bounded.h"
#include "grade/sandbox.h"
#include "plan/plan.h"
#include "report/trace_folder.h"
#include "run/pipeline.h"
#include "scene/load.h"

namespace pt::grade {
namespace {

namespace fs = std::filesystem;

// A scene's name in reports and scratch folders: its file name without .json, and only
// characters that are safe in a path and in XML.
std::string scene_name(const fs::path& p) {
  std::string s = p.stem().string(), o;
  for (char c : s)
    o +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return o.empty() ? "scene" : o;
}

uint64_t largest_file(const std::string& dir) {
  uint64_t m = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec)) m = std::max<uint64_t>(m, e.file_size(ec));
  return m;
}

// A submission's files may be somewhat larger than the reference's (longer numbers, extra
// fields), never without bound.
FolderLimits limits_from(const std::string& reference_dir) {
  FolderLimits l;
  const uint64_t ref = largest_file(reference_dir);
  l.max_json_bytes =
      std::min<uint64_t>(l.max_json_bytes, std::max<uint64_t>(uint64_t(16) << 20, 4 * ref));
  return l;
}

}  // namespace

ScratchDir::ScratchDir(const std::string& parent) {
  std::string base = parent.empty() ? fs::temp_directory_path().string() : parent;
  std::error_code ec;
  fs::create_directories(base, ec);
  std::string templ = base + "/pipetrace-grade-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data()))
    throw std::runtime_error(base + ": cannot make a scratch folder: " + std::strerror(errno));
  path = buf.data();
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  // never follows symlinks: a link the submission left is removed, not its target
  fs::remove_all(path, ec);
}

void reference_trace(const std::string& scene_path, const std::string& out_dir) {
  Scene scene = load_scene(scene_path);
  const Plan plan = make_plan(scene, PlanOptions{true});
  TraceFilter filter;
  filter.window = std::array<int, 4>{0, 0, scene.width, scene.height};
  filter.snapshot_every = 0;
  fs::create_directories(out_dir);
  Recorder rec(out_dir, filter);
  const RunResult r = run_pipeline(scene, plan, rec);
  write_trace(scene, plan, r, rec, false);
}

std::vector<std::string> submission_command(const std::string& binary,
                                            const std::string& scene_path,
                                            const std::string& out_dir, int width, int height) {
  return {binary,
          "trace",
          scene_path,
          "-o",
          out_dir,
          "--full-plan",
          "--window",
          "0,0," + std::to_string(width) + "," + std::to_string(height),
          "--snapshot-every",
          "0",
          "--no-pictures"};
}

std::vector<fs::path> list_scenes(const std::string& where, const std::string& what) {
  std::error_code ec;
  std::vector<fs::path> scenes;
  if (fs::is_directory(where, ec)) {
    for (const auto& e : fs::directory_iterator(where, ec))
      if (e.path().extension() == ".json" && e.is_regular_file(ec)) scenes.push_back(e.path());
    std::sort(scenes.begin(), scenes.end());
  } else if (fs::is_regular_file(where, ec)) {
    scenes.push_back(where);
  }
  if (scenes.empty())
    throw InputError(what + " " + where + ": no scene files (*.json) to grade with");
  return scenes;
}

namespace {

struct GradedScene {
  fs::path file;
  std::string name;
  bool hidden = false;
};

// The visible scenes under their own names, then the hidden ones as hidden-1, hidden-2, ...: a
// hidden scene's file name may give it away (gen names its scenes after their seeds).
std::vector<GradedScene> graded_scenes(const BinaryOptions& opt) {
  std::vector<GradedScene> out;
  std::vector<std::string> visible = opt.more_scenes, hidden = opt.more_hidden;
  if (!opt.hidden.empty()) hidden.insert(hidden.begin(), opt.hidden);
  if (!opt.scenes.empty() || (visible.empty() && hidden.empty()))
    visible.insert(visible.begin(), opt.scenes);
  for (const std::string& where : visible)
    for (const fs::path& f : list_scenes(where, "--scenes"))
      out.push_back({f, scene_name(f), false});
  int n = 0;
  for (const std::string& where : hidden)
    for (const fs::path& f : list_scenes(where, "--hidden-scenes"))
      out.push_back({f, "hidden-" + std::to_string(++n), true});
  if (out.size() > 1000) throw InputError("--scenes: more than 1000 scenes; grade with fewer");
  return out;
}

}  // namespace

namespace {

// The checks before anything runs: the submission's user can run the binary and cannot read the
// hidden scenes.
void check_reach(const BinaryOptions& opt, const std::string& binary, const RunAs& user,
                 const std::vector<GradedScene>& scenes) {
  if (std::string why = unreachable(binary, user, true); !why.empty())
    throw InputError(opt.binary + ": the submission would run as " + user.name +
                     ", who cannot run it: " + why +
                     "; build it where every user may pass, read and run it");
  for (const GradedScene& g : scenes)
    if (g.hidden && user.drop && unreachable(g.file, user, false).empty())
      throw InputError("--hidden-scenes " + opt.hidden + ": the submission runs as " + user.name +
                       ", who can read " + g.file.string() +
                       "; keep hidden scenes in a folder only root may enter (chmod 0700)");
}

// A folder for the submission's user, which it must be able to reach.
void make_box(const std::string& box, const RunAs& user, const BinaryOptions& opt) {
  make_private_folder(box, user);
  if (std::string why = unreachable(box, user, false); !why.empty())
    throw InputError(
        "--work " + (opt.work.empty() ? fs::temp_directory_path().string() : opt.work) +
        ": the submission runs as " + user.name + ", who cannot reach its folder there: " + why +
        "; choose a --work folder every user may pass through, as /tmp");
}

// One scene's run: where its copy, its traces and its output go.
struct Job {
  std::string name, tag, box, scene, ref, sub;
  int width = 0, height = 0;
  FolderLimits limits;
};

// Makes the job's folder, gives it a copy of the scene and traces that copy with the reference.
Job prepare(const GradedScene& g, size_t k, const std::string& box_parent, const std::string& mine,
            const RunAs& user, const BinaryOptions& opt) {
  Job j;
  j.name = g.name, j.tag = std::to_string(k) + "-" + g.name;
  j.box = box_parent + "/box-" + j.tag, j.ref = mine + "/reference-" + j.tag,
  j.sub = j.box + "/trace";
  make_box(j.box, user, opt);
  // The submission reads a copy in its folder, under the scene's name (a hidden scene's file
  // name may give it away: gen names its scenes after their seeds); the reference reads the
  // same copy, so both trace the same files.
  j.scene = stage_scene(fs::absolute(g.file), j.box, g.name);
  try {
    reference_trace(j.scene, j.ref);
    const Scene s = load_scene(j.scene);
    j.width = s.width, j.height = s.height;
  } catch (const InputError& e) {
    throw InputError(
        g.file.string() +
        ": the reference refuses this scene, so it cannot grade with it: " + e.what() +
        " (the submission and the reference trace a copy of the scene, with the files it names by a path inside its folder)");
  }
  j.limits = limits_from(j.ref);
  return j;
}

// --batch: every job in one run of the submission (its timeout theirs together); which of
// them it left a finished trace for.
std::vector<bool> run_batch(const std::vector<Job>& jobs, const std::string& binary,
                            const std::string& box, const std::string& mine, const RunAs& user,
                            double timeout) {
  const std::string list = box + "/scenes.txt";
  {
    std::ofstream o(list, std::ios::binary);
    for (const Job& j : jobs) o << j.scene << '\t' << j.sub << '\n';
    if (!o) throw std::runtime_error(list + ": cannot write the batch's list");
  }
  uint64_t max = 0;
  for (const Job& j : jobs) max = std::max(max, 2 * j.limits.max_json_bytes);
  run_bounded(batch_command(binary, list), timeout * double(jobs.size()),
              mine + "/output-batch.txt", max, 8192, Confinement{box, user});
  // The batch could write in every job's folder: one it swapped for a symlink is not finished
  // (the trace folder's own check sees only the link at its end).
  std::vector<bool> done;
  for (const Job& j : jobs) {
    struct stat st {};
    const bool real = ::lstat(j.box.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    done.push_back(real && TraceFolder(j.sub, "submission", j.limits).check().empty());
  }
  return done;
}

// The job's result: its trace compared, or why there is none. `finished`: a batch wrote it (its
// output, all scenes' together, is never shown: a hidden scene's might be in it).
SceneResult run_job(const Job& j, bool finished, const std::string& binary, const std::string& mine,
                    const RunAs& user, double timeout, const ToleranceOverrides& tolerances) {
  Outcome out;
  out.started = out.exited = true;
  if (!finished) {
    std::error_code ec;
    fs::remove_all(j.sub, ec);  // what a batch that failed on it left
    out = run_bounded(submission_command(binary, j.scene, j.sub, j.width, j.height), timeout,
                      mine + "/output-" + j.tag + ".txt", 2 * j.limits.max_json_bytes, 8192,
                      Confinement{j.box, user});
  }
  const TraceFolder R(j.ref, "reference"), S(j.sub, "submission", j.limits);
  if (!(out.exited && out.code == 0))
    return failed_scene(j.name, out.describe(timeout), out.output);
  if (std::string why = S.check(); !why.empty())
    return failed_scene(j.name, "the submission exited normally but left no finished trace: " + why,
                        out.output);
  return compare_traces(R, S, j.name, mine, tolerances);
}

}  // namespace

std::vector<std::string> batch_command(const std::string& binary, const std::string& list) {
  return {binary,     "trace", "--batch",          list, "--full-plan",
          "--window", "all",   "--snapshot-every", "0",  "--no-pictures"};
}

std::vector<SceneResult> grade_binary(const BinaryOptions& opt) {
  std::error_code ec;
  const std::vector<GradedScene> scenes = graded_scenes(opt);
  if (!fs::is_regular_file(opt.binary, ec) || ::access(opt.binary.c_str(), X_OK) != 0)
    throw InputError(opt.binary + ": no such executable; give the submission's pipetrace binary");
  if (!(opt.timeout > 0 && opt.timeout <= 3600))
    throw InputError("--timeout: expected 0 to 3600 seconds");
  const std::string binary = fs::absolute(opt.binary).string();
  const RunAs user = run_as_user(opt.run_as);
  check_reach(opt, binary, user, scenes);
  ScratchDir scratch(opt.work);
  // The grader's own files (the reference's traces, the submission's output) in a folder only
  // it may enter; beside it, a folder for each run of the submission, only its user may enter
  // (with --batch, one for the batch holding one for each scene).
  const std::string mine = scratch.path + "/grader";
  make_private_folder(mine, RunAs{});
  if (user.drop) ::chmod(scratch.path.c_str(), 0711);  // its user may pass through, not list
  // A job is prepared (its folder made, its scene copied in) just before its run and removed
  // after it, and every visible scene is done before any hidden one is prepared: no run can
  // reach a hidden scene but that scene's own (or, with --batch, its batch's, all hidden, whose
  // output is never shown), except what earlier runs left (in /tmp, say), and earlier runs
  // are of visible scenes or of hidden ones whose details are not shown.
  std::vector<SceneResult> results;
  const size_t visible = size_t(
      std::find_if(scenes.begin(), scenes.end(), [](const GradedScene& g) { return g.hidden; }) -
      scenes.begin());
  for (const auto& [first, last] :
       {std::pair{size_t(0), visible}, std::pair{visible, scenes.size()}}) {
    // --batch: the group in one run, its timeout theirs together, each in a folder of the
    // batch's; a scene it left without a finished trace runs again on its own, in a fresh folder.
    const std::string batch_box = scratch.path + (first == 0 ? "/batch-visible" : "/batch-hidden");
    std::vector<Job> batched;
    std::vector<bool> finished;
    if (opt.batch && first < last) {
      make_box(batch_box, user, opt);
      for (size_t k = first; k < last; ++k)
        batched.push_back(prepare(scenes[k], k, batch_box, mine, user, opt));
      finished = run_batch(batched, binary, batch_box, mine, user, opt.timeout);
    }
    for (size_t k = first; k < last; ++k) {
      const bool done = opt.batch && finished[k - first];
      if (opt.batch && !done)
        fs::remove_all(batched[k - first].box, ec), fs::remove_all(batched[k - first].ref, ec);
      const Job j =
          done ? batched[k - first] : prepare(scenes[k], k, scratch.path, mine, user, opt);
      results.push_back(run_job(j, done, binary, mine, user, opt.timeout, opt.tolerances));
      results.back().hidden = scenes[k].hidden;
      if (scenes[k].hidden && !opt.show_hidden) hide_details(results.back());
      if (!opt.keep.empty()) {
        const std::string dest = opt.keep + "/" + j.tag;
        fs::remove_all(dest, ec);
        fs::create_directories(dest, ec);
        fs::rename(j.ref, dest + "/reference", ec);
        fs::rename(j.sub, dest + "/submission", ec);
      }
      fs::remove_all(j.ref, ec);
      // never follows symlinks: a link the submission left is removed, not its target
      fs::remove_all(j.box, ec);
    }
    fs::remove_all(batch_box, ec);
  }
  return results;
}

SceneResult grade_folders(const std::string& reference, const std::string& submission,
                          const std::string& work, const ToleranceOverrides& tolerances) {
  const TraceFolder R(reference, "reference");
  if (std::string why = R.check(); !why.empty())
    throw InputError("--reference " + reference + ": " + why);
  const TraceFolder S(submission, "submission", limits_from(reference));
  const std::string name =
      scene_name(fs::path(submission).filename().empty() ? fs::path(submission).parent_path()
                                                         : fs::path(submission));
  if (std::string why = S.check(); !why.empty())
    return failed_scene(name, "--submission " + submission + ": " + why);
  ScratchDir scratch(work);
  return compare_traces(R, S, name, scratch.path, tolerances);
}

}  // namespace pt::grade
