// Grading what a submission does, not what it hands in: the reference traces each scene in this
// process, the submission's pipetrace binary traces it in a child process (with a timeout, its
// output captured and bounded, the files it may write bounded), and the two traces are compared.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "grade/compare.h"

namespace pt::grade {

// The trace the grader compares: every stage, every polygon, every pixel's fragments (a window
// over the whole image), the full plan (nothing skipped: every polygon goes through the stage
// being graded), one final z-buffer snapshot, no pictures.
void reference_trace(const std::string& scene_path, const std::string& out_dir);
// The same trace made by another pipetrace binary: its command line.
std::vector<std::string> submission_command(const std::string& binary, const std::string& scene_path, const std::string& out_dir,
                                            int width, int height);

struct Outcome {
  bool started = false, exited = false, timed_out = false;
  int code = 0, signal = 0;
  double seconds = 0;
  std::string output;  // stdout and stderr together, at most max_output bytes
  bool truncated = false;
  std::string describe(double timeout) const;  // "crashed with signal 11 (Segmentation fault) after 0.2 s", ...
};
// Runs argv[0] with argv in its own process group, stdin from /dev/null, stdout and stderr into
// `log`, no file larger than max_file_bytes, killed (with its whole group) after `timeout` s.
Outcome run_bounded(const std::vector<std::string>& argv, double timeout, const std::string& log, uint64_t max_file_bytes,
                    size_t max_output = 8192);

// The scene files of `where` (a folder of *.json, in name order, or one file); `what` names the
// option (or the config's set) in the error when there are none.
std::vector<std::filesystem::path> list_scenes(const std::string& where, const std::string& what);

struct BinaryOptions {
  std::string scenes;    // a folder of scene files (*.json), or one scene file
  std::string hidden;    // the same for hidden scenes: graded alike, named hidden-1, hidden-2, ...
  bool show_hidden = false;  // report a hidden scene's divergences in full (else hide_details)
  std::string binary;    // the submission's pipetrace
  double timeout = 30;   // seconds per scene
  std::string work;      // where the scratch folder goes ("": the system's temporary folder)
  std::string keep;      // keep both traces of every scene here ("": remove them)
  std::vector<std::string> more_scenes, more_hidden;  // more of each (folders or files), after `scenes` and `hidden`
  ToleranceOverrides tolerances;  // a course's, in place of the defaults
};
std::vector<SceneResult> grade_binary(const BinaryOptions& o);

// Two trace folders already written (`pipetrace trace` made both).
SceneResult grade_folders(const std::string& reference, const std::string& submission, const std::string& work = "",
                          const ToleranceOverrides& tolerances = {});

// A scratch folder of the grader's own (mode 0700), removed when this goes.
struct ScratchDir {
  explicit ScratchDir(const std::string& parent);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string path;
};

}  // namespace pt::grade
