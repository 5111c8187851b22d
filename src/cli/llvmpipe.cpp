#include "cli/llvmpipe.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

extern char** environ;

namespace pt {
namespace {

// This process's environment with LP_NUM_THREADS replaced: llvmpipe reads it when it starts.
std::vector<std::string> child_environment(int threads) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "LP_NUM_THREADS=", 15) != 0) env.emplace_back(*e);
  env.push_back("LP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

// Runs argv with env, its stdout read into `out` (stderr stays the terminal's); the wait status.
int spawn_and_read(std::vector<std::string> argv, std::vector<std::string> env, std::string& out) {
  int fd[2];
  if (pipe(fd) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fd[0]);
  posix_spawn_file_actions_addclose(&actions, fd[1]);
  pid_t pid = 0;
  const int failed = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, pointers(argv).data(),
                                 pointers(env).data());
  posix_spawn_file_actions_destroy(&actions);
  close(fd[1]);
  char buffer[4096];
  for (ssize_t n; !failed && (n = read(fd[0], buffer, sizeof buffer)) > 0;)
    out.append(buffer, size_t(n));
  close(fd[0]);
  int status = -1;
  if (failed || waitpid(pid, &status, 0) != pid) return -1;
  return status;
}

LlvmpipeRun parse(const std::string& out) {
  LlvmpipeRun r;
  try {
    const nlohmann::json j = nlohmann::json::parse(out);
    r.median_ms = j.at("ms").at("median"), r.low_ms = j.at("ms").at("low"),
    r.high_ms = j.at("ms").at("high");
    r.covered_pixels = j.at("covered_pixels");
    r.renderer = j.at("renderer");
    r.peak_rss_mib = j.at("peak_rss_mib");
  } catch (const std::exception& e) {
    r.error = "pipetrace-llvmpipe printed no JSON bench can read (" + std::string(e.what()) +
              "): \"" + out + "\"";
  }
  return r;
}

}  // namespace

std::optional<std::string> find_llvmpipe() {
  std::error_code ec;
  if (const char* given = std::getenv("PIPETRACE_LLVMPIPE"); given && *given) {
    if (std::filesystem::is_regular_file(given, ec)) return std::string(given);
    std::fprintf(
        stderr,
        "pipetrace bench: PIPETRACE_LLVMPIPE is \"%s\", which is not a file: llvmpipe is not measured "
        "(unset it to use the comparator beside pipetrace)\n",
        given);
    return std::nullopt;
  }
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const auto beside = self.parent_path() / "pipetrace-llvmpipe";
  if (!std::filesystem::is_regular_file(beside, ec)) return std::nullopt;
  return beside.string();
}

LlvmpipeRun run_llvmpipe(const std::string& exe, int frequency, bool cull, int size, int runs,
                         int threads) {
  std::string out;
  const int status =
      spawn_and_read({exe, "--frequency", std::to_string(frequency), "--cull", cull ? "on" : "off",
                      "--size", std::to_string(size), "--runs", std::to_string(runs)},
                     child_environment(threads), out);
  LlvmpipeRun r;
  if (status == -1)
    r.error = "could not run " + exe + " (set PIPETRACE_LLVMPIPE to the comparator, or rebuild)";
  else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    r.error = exe + " failed (" +
              (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                 : std::string("killed")) +
              "; its message is above)";
  return r.error.empty() ? parse(out) : r;
}

}  // namespace pt
