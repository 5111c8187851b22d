#include "grade/bounded.h"

#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "grade/reap.h"

extern char** environ;

namespace pt::grade {
namespace {

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

// The grader's environment, but HOME and TMPDIR in the child's own folder: what it leaves
// there goes with the folder.
std::vector<std::string> child_environment(const std::string& cwd) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string s = *e;
    if (cwd.empty() || (s.rfind("HOME=", 0) != 0 && s.rfind("TMPDIR=", 0) != 0)) env.push_back(s);
  }
  if (!cwd.empty()) env.push_back("HOME=" + cwd), env.push_back("TMPDIR=" + cwd);
  return env;
}

std::vector<char*> pointers(const std::vector<std::string>& v) {
  std::vector<char*> p;
  for (const std::string& s : v) p.push_back(const_cast<char*>(s.c_str()));
  p.push_back(nullptr);
  return p;
}

constexpr rlim_t kMaxProcesses = 512;

[[noreturn]] void child_fails(const char* msg) {
  (void)!::write(2, msg, std::strlen(msg));
  ::_exit(127);
}

// In the child, between fork and exec: only async-signal-safe calls. Each step that confines
// it must succeed, or it does not run at all.
[[noreturn]] void become_submission(char* const* argv, char* const* envp, int in, int out,
                                    uint64_t max_file_bytes, const Confinement& where) {
  ::setpgid(0, 0);
  ::dup2(in, 0), ::dup2(out, 1), ::dup2(out, 2);
  // Nothing else the grader has open (or a library opened without O_CLOEXEC) reaches it.
  if (::syscall(SYS_close_range, 3u, ~0u, 0u) != 0)
    child_fails("pipetrace grade: cannot close the grader's files for the submission\n");
  struct rlimit fsize = {rlim_t(max_file_bytes), rlim_t(max_file_bytes)};
  struct rlimit core = {0, 0};
  ::setrlimit(RLIMIT_FSIZE, &fsize);
  ::setrlimit(RLIMIT_CORE, &core);
  // A fork bomb stops at kMaxProcesses of the unprivileged user's (threads count: pipetrace
  // itself starts one per core); the grader then ends them all.
  struct rlimit procs = {kMaxProcesses, kMaxProcesses};
  if (where.user.drop && ::setrlimit(RLIMIT_NPROC, &procs) != 0)
    child_fails("pipetrace grade: cannot limit the submission's processes\n");
  if (!where.cwd.empty() && ::chdir(where.cwd.c_str()) != 0)
    child_fails("pipetrace grade: cannot enter the submission's folder\n");
  if (where.user.drop) {
    // Groups first: once the user is not root it may not change them.
    if (::setgroups(0, nullptr) != 0 || ::setgid(where.user.gid) != 0 ||
        ::setuid(where.user.uid) != 0)
      child_fails(
          "pipetrace grade: cannot switch to the unprivileged user to run the submission\n");
    if (::setuid(0) == 0)
      child_fails("pipetrace grade: the submission would still be able to become root\n");
  }
  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0)
    child_fails("pipetrace grade: cannot set no_new_privs for the submission\n");
  ::execve(argv[0], argv, envp);
  child_fails("pipetrace grade: cannot run the submission binary\n");
}

}  // namespace

std::string Outcome::describe(double timeout) const {
  if (!started) return "the submission could not be started";
  if (timed_out)
    return "the submission did not finish within " + seconds_text(timeout) + " and was stopped";
  if (signal) {
    const char* name = strsignal(signal);
    return "the submission crashed with signal " + std::to_string(signal) + " (" +
           (name ? name : "?") + ") after " + seconds_text(seconds) +
           (signal == SIGXFSZ ? ": it wrote a file larger than the grader allows" : "");
  }
  if (code == 127 && output.find("cannot run the submission binary") != std::string::npos)
    return "the submission binary cannot be run (is it an executable?)";
  if (code == 127 && output.rfind("pipetrace grade: ", 0) == 0)
    return "the grader could not confine the submission, so it did not run it: " +
           output.substr(17, output.find('\n') - 17);
  return "the submission exited with code " + std::to_string(code) + " after " +
         seconds_text(seconds) +
         (code == 1   ? " (pipetrace's code for bad input: it refused the scene)"
          : code == 3 ? " (pipetrace's code for an internal error)"
                      : "");
}

Outcome run_bounded(const std::vector<std::string>& args, double timeout, const std::string& log,
                    uint64_t max_file_bytes, size_t max_output, const Confinement& where) {
  Outcome o;
  std::vector<char*> argv = pointers(args);
  const std::vector<std::string> env = child_environment(where.cwd);
  std::vector<char*> envp = pointers(env);
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (out < 0 || in < 0)
    throw std::runtime_error(log + ": cannot open for the submission's output");
  Subreaper reaper;  // from before the fork: whatever the submission orphans comes back here
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) become_submission(argv.data(), envp.data(), in, out, max_file_bytes, where);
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
  ::kill(-pid, SIGKILL);                   // whatever it left running in its group
  o.leftovers = reaper.end_descendants();  // and in any other group or session
  if (!o.timed_out) {
    if (WIFEXITED(status))
      o.exited = true, o.code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status))
      o.signal = WTERMSIG(status);
  }
  std::ifstream f(log, std::ios::binary);
  o.output.resize(max_output + 1);
  f.read(o.output.data(), std::streamsize(max_output + 1));
  o.output.resize(size_t(f.gcount()));
  if (o.output.size() > max_output) o.output.resize(max_output), o.truncated = true;
  if (o.truncated)
    o.output +=
        "\n[... cut: the submission printed more than " + std::to_string(max_output) + " bytes]";
  return o;
}

}  // namespace pt::grade
