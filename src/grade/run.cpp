#include "grade/run.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "pipeline/pipeline.h"
#include "plan/plan.h"
#include "scene/load.h"

namespace pt::grade {
namespace {

namespace fs = std::filesystem;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

// A scene's name in reports and scratch folders: its file name without .json, and only
// characters that are safe in a path and in XML.
std::string scene_name(const fs::path& p) {
  std::string s = p.stem().string(), o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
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
  l.max_json_bytes = std::min<uint64_t>(l.max_json_bytes, std::max<uint64_t>(uint64_t(16) << 20, 4 * ref));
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
  if (!::mkdtemp(buf.data())) throw std::runtime_error(base + ": cannot make a scratch folder: " + std::strerror(errno));
  path = buf.data();
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path, ec);  // never follows symlinks: a link the submission left is removed, not its target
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

std::vector<std::string> submission_command(const std::string& binary, const std::string& scene_path, const std::string& out_dir,
                                            int width, int height) {
  return {binary, "trace", scene_path, "-o", out_dir, "--full-plan", "--window",
          "0,0," + std::to_string(width) + "," + std::to_string(height), "--snapshot-every", "0", "--no-pictures"};
}

std::string Outcome::describe(double timeout) const {
  if (!started) return "the submission could not be started";
  if (timed_out) return "the submission did not finish within " + seconds_text(timeout) + " and was stopped";
  if (signal) {
    const char* name = strsignal(signal);
    return "the submission crashed with signal " + std::to_string(signal) + " (" + (name ? name : "?") + ") after " + seconds_text(seconds) +
           (signal == SIGXFSZ ? ": it wrote a file larger than the grader allows" : "");
  }
  if (code == 127 && output.find("cannot run the submission binary") != std::string::npos) return "the submission binary cannot be run (is it an executable?)";
  return "the submission exited with code " + std::to_string(code) + " after " + seconds_text(seconds) +
         (code == 1 ? " (pipetrace's code for bad input: it refused the scene)" : code == 3 ? " (pipetrace's code for an internal error)" : "");
}

Outcome run_bounded(const std::vector<std::string>& args, double timeout, const std::string& log, uint64_t max_file_bytes, size_t max_output) {
  Outcome o;
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (out < 0 || in < 0) throw std::runtime_error(log + ": cannot open for the submission's output");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::setpgid(0, 0);
    ::dup2(in, 0), ::dup2(out, 1), ::dup2(out, 2);
    struct rlimit fsize = {rlim_t(max_file_bytes), rlim_t(max_file_bytes)};
    struct rlimit core = {0, 0};
    ::setrlimit(RLIMIT_FSIZE, &fsize);
    ::setrlimit(RLIMIT_CORE, &core);
    ::execv(argv[0], argv.data());
    const char msg[] = "pipetrace grade: cannot run the submission binary\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(out), ::close(in);
  if (pid < 0) return o;
  o.started = true;
  ::setpgid(pid, pid);  // from this side too: the child may not have run yet
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    if (o.seconds > timeout) {
      ::kill(-pid, SIGKILL), ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      o.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(o.seconds < 1 ? 2 : 20));
  }
  ::kill(-pid, SIGKILL);  // whatever it left running in its group
  if (!o.timed_out) {
    if (WIFEXITED(status)) o.exited = true, o.code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
  }
  std::ifstream f(log, std::ios::binary);
  o.output.resize(max_output + 1);
  f.read(o.output.data(), std::streamsize(max_output + 1));
  o.output.resize(size_t(f.gcount()));
  if (o.output.size() > max_output) o.output.resize(max_output), o.truncated = true;
  if (o.truncated) o.output += "\n[... cut: the submission printed more than " + std::to_string(max_output) + " bytes]";
  return o;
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
  if (scenes.empty()) throw InputError(what + " " + where + ": no scene files (*.json) to grade with");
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
  if (!opt.scenes.empty() || (visible.empty() && hidden.empty())) visible.insert(visible.begin(), opt.scenes);
  for (const std::string& where : visible)
    for (const fs::path& f : list_scenes(where, "--scenes")) out.push_back({f, scene_name(f), false});
  int n = 0;
  for (const std::string& where : hidden)
    for (const fs::path& f : list_scenes(where, "--hidden-scenes")) out.push_back({f, "hidden-" + std::to_string(++n), true});
  if (out.size() > 1000) throw InputError("--scenes: more than 1000 scenes; grade with fewer");
  return out;
}

}  // namespace

std::vector<SceneResult> grade_binary(const BinaryOptions& opt) {
  std::error_code ec;
  const std::vector<GradedScene> scenes = graded_scenes(opt);
  if (!fs::is_regular_file(opt.binary, ec) || ::access(opt.binary.c_str(), X_OK) != 0)
    throw InputError(opt.binary + ": no such executable; give the submission's pipetrace binary");
  if (!(opt.timeout > 0 && opt.timeout <= 3600)) throw InputError("--timeout: expected 0 to 3600 seconds");
  const std::string binary = fs::absolute(opt.binary).string();
  ScratchDir scratch(opt.work);
  std::vector<SceneResult> results;
  for (size_t k = 0; k < scenes.size(); ++k) {
    const std::string& name = scenes[k].name;
    std::string scene = fs::absolute(scenes[k].file).string();
    if (scenes[k].hidden) {
      // The submission reads a copy under the neutral name (so a hidden scene must hold all it
      // needs, as gen's do: a mesh or texture beside the original is not beside the copy).
      const std::string copy = scratch.path + "/" + name + ".json";
      fs::copy_file(scene, copy, fs::copy_options::overwrite_existing, ec);
      if (ec) throw InputError("--hidden-scenes: cannot copy " + scene + " into the grader's scratch folder: " + ec.message());
      scene = copy;
    }
    const std::string tag = std::to_string(k) + "-" + name;
    const std::string ref = scratch.path + "/reference-" + tag, sub = scratch.path + "/submission-" + tag;
    Scene s;
    try {
      reference_trace(scene, ref);
      s = load_scene(scene);
    } catch (const InputError& e) {
      throw InputError(scenes[k].file.string() + ": the reference refuses this scene, so it cannot grade with it: " + e.what());
    }
    const FolderLimits limits = limits_from(ref);
    const Outcome out = run_bounded(submission_command(binary, scene, sub, s.width, s.height), opt.timeout, scratch.path + "/output-" + tag + ".txt",
                                    2 * limits.max_json_bytes);
    const TraceFolder R(ref, "reference"), S(sub, "submission", limits);
    if (!(out.exited && out.code == 0)) {
      results.push_back(failed_scene(name, out.describe(opt.timeout), out.output));
    } else if (std::string why = S.check(); !why.empty()) {
      results.push_back(failed_scene(name, "the submission exited normally but left no finished trace: " + why, out.output));
    } else {
      results.push_back(compare_traces(R, S, name, scratch.path, opt.tolerances));
    }
    results.back().hidden = scenes[k].hidden;
    if (scenes[k].hidden && !opt.show_hidden) hide_details(results.back());
    if (!opt.keep.empty()) {
      const std::string dest = opt.keep + "/" + tag;
      fs::remove_all(dest, ec);
      fs::create_directories(dest, ec);
      fs::rename(ref, dest + "/reference", ec);
      fs::rename(sub, dest + "/submission", ec);
    }
    fs::remove_all(ref, ec);
    fs::remove_all(sub, ec);
  }
  return results;
}

SceneResult grade_folders(const std::string& reference, const std::string& submission, const std::string& work,
                          const ToleranceOverrides& tolerances) {
  const TraceFolder R(reference, "reference");
  if (std::string why = R.check(); !why.empty()) throw InputError("--reference " + reference + ": " + why);
  const TraceFolder S(submission, "submission", limits_from(reference));
  const std::string name = scene_name(fs::path(submission).filename().empty() ? fs::path(submission).parent_path() : fs::path(submission));
  if (std::string why = S.check(); !why.empty()) return failed_scene(name, "--submission " + submission + ": " + why);
  ScratchDir scratch(work);
  return compare_traces(R, S, name, scratch.path, tolerances);
}

}  // namespace pt::grade
