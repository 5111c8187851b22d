#include "grade/reap.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace pt::grade {

namespace fs = std::filesystem;

std::set<pid_t> children_of(pid_t parent) {
  std::set<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        }))
      continue;
    std::ifstream in(e.path() / "stat");
    std::string stat;
    if (!std::getline(in, stat)) continue;  // it ended meanwhile
    // "pid (comm) state ppid ...": comm may hold blanks and ')', so read after the last ')'.
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == parent)
      out.insert(pid_t(std::stoi(name)));
  }
  return out;
}

Subreaper::Subreaper() {
  ::prctl(PR_GET_CHILD_SUBREAPER, &previous_, 0, 0, 0);
  ::prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0);
  before_ = children_of(::getpid());
}

Subreaper::~Subreaper() {
  end_descendants();
  ::prctl(PR_SET_CHILD_SUBREAPER, previous_, 0, 0, 0);
}

int Subreaper::end_descendants() {
  int ended = 0;
  // Each pass ends this process's children; their own children are handed up to it as they
  // die, and the next pass ends those. Bounded, in case something forks faster than it dies.
  for (int pass = 0; pass < 10000; ++pass) {
    std::set<pid_t> kids = children_of(::getpid());
    for (pid_t p : before_) kids.erase(p);
    if (kids.empty()) break;
    for (pid_t p : kids) ::kill(p, SIGKILL);
    for (pid_t p : kids) {
      while (::waitpid(p, nullptr, 0) < 0 && errno == EINTR) {}
      ++ended;
    }
  }
  return ended;
}

}  // namespace pt::grade
