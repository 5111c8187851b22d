// Grading what a submission does, not what it hands in: the reference traces each scene in this
// process, the submission's pipetrace binary traces it in a child process (with a timeout, its
// output captured and bounded, the files it may write bounded), and the two traces are compared.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "grade/bounded.h"
#include "grade/compare.h"

namespace pt::grade {

// The trace the grader compares: every stage, every polygon, every pixel's fragments (a window
// over the whole image), the full plan (nothing skipped: every polygon goes through the stage
// being graded), one final z-buffer snapshot, no pictures.
void reference_trace(const std::string& scene_path, const std::string& out_dir);
// The same trace made by another pipetrace binary: its command line.
std::vector<std::string> submission_command(const std::string& binary,
                                            const std::string& scene_path,
                                            const std::string& out_dir, int width, int height);

// All of a batch's traces (`trace --batch LIST`, LIST's lines SCENE<TAB>OUTDIR) in one run.
std::vector<std::string> batch_command(const std::string& binary, const std::string& list);

// The scene files of `where` (a folder of *.json, in name order, or one file); `what` names the
// option (or the config's set) in the error when there are none.
std::vector<std::filesystem::path> list_scenes(const std::string& where, const std::string& what);

struct BinaryOptions {
  std::string scenes;  // a folder of scene files (*.json), or one scene file
  std::string hidden;  // the same for hidden scenes: graded alike, named hidden-1, hidden-2, ...
  bool show_hidden = false;  // report a hidden scene's divergences in full (else hide_details)
  std::string binary;        // the submission's pipetrace
  double timeout = 30;       // seconds per scene
  std::string work;          // where the scratch folder goes ("": the system's temporary folder)
  std::string keep;          // keep both traces of every scene here ("": remove them)
  // run the submission once for every scene (trace --batch), each scene it fails on again alone
  bool batch = false;
  std::string run_as;  // a grader running as root runs the submission as this user ("": nobody)
  // more of each (folders or files), after `scenes` and `hidden`
  std::vector<std::string> more_scenes, more_hidden;
  ToleranceOverrides tolerances;  // a course's, in place of the defaults
};
std::vector<SceneResult> grade_binary(const BinaryOptions& o);

// Two trace folders already written (`pipetrace trace` made both).
SceneResult grade_folders(const std::string& reference, const std::string& submission,
                          const std::string& work = "", const ToleranceOverrides& tolerances = {});

// A scratch folder of the grader's own (mode 0700; grade_binary opens it to 0711 for the user it
// runs the submission as, whose folders in it are that user's, its own in a 0700 one), removed when
// this goes.
struct ScratchDir {
  explicit ScratchDir(const std::string& parent);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string path;
};

}  // namespace pt::grade
