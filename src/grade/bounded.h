// Running the submitted build bounded (issue 5, sandboxed in issue 16): a timeout, its output
// captured and bounded, the files it may write bounded, no core files, no new privileges
// (PR_SET_NO_NEW_PRIVS: a set-user-ID program it runs gains nothing), in a working folder of
// its own, as an unprivileged user when the grader is root (sandbox.h), and every process it
// started ended when it ends or is stopped (reap.h).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "grade/sandbox.h"

namespace pt::grade {

struct Outcome {
  bool started = false, exited = false, timed_out = false;
  int code = 0, signal = 0;
  double seconds = 0;
  std::string output;  // stdout and stderr together, at most max_output bytes
  bool truncated = false;
  int leftovers = 0;  // processes it left behind, ended by the grader
  // "crashed with signal 11 (Segmentation fault) after 0.2 s", ...
  std::string describe(double timeout) const;
};

// Where the child runs: its working folder (also its HOME and TMPDIR; "" leaves the grader's,
// for tests of the bounds alone) and its user.
struct Confinement {
  std::string cwd;
  RunAs user;
};

// Runs argv[0] with argv in its own process group, stdin from /dev/null, stdout and stderr into
// `log`, no file larger than max_file_bytes, killed after `timeout` s; then ends every process
// it left, whatever its group or session.
Outcome run_bounded(const std::vector<std::string>& argv, double timeout, const std::string& log,
                    uint64_t max_file_bytes, size_t max_output = 8192,
                    const Confinement& where = {});

}  // namespace pt::grade
