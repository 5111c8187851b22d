// Ending every process a submission started (issue 16). A process group is not enough: a child
// that calls setsid() leaves it and would outlive the grading (and, say, rewrite the trace while
// the grader reads it). So while a submission runs the grader is a child subreaper: whatever
// the submission orphans is handed to the grader instead of to init, and is ended here.
#pragma once
#include <sys/types.h>

#include <set>

namespace pt::grade {

// The processes whose parent is `parent`, read off /proc/*/stat.
std::set<pid_t> children_of(pid_t parent);

// While it lives, this process is a child subreaper (prctl PR_SET_CHILD_SUBREAPER); it puts
// the previous setting back when it goes. `end_descendants` kills (SIGKILL) and reaps every
// child of this process but the ones it had when this was made, then their children (handed up
// to it as their parents die), until none is left.
class Subreaper {
 public:
  Subreaper();
  ~Subreaper();
  Subreaper(const Subreaper&) = delete;
  Subreaper& operator=(const Subreaper&) = delete;
  // How many processes it ended.
  int end_descendants();

 private:
  int previous_ = 0;
  std::set<pid_t> before_;
};

}  // namespace pt::grade
