// Helpers for tests that run the pipetrace binary: scratch folders, quoting, capture.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "scratch.h"

namespace fs = std::filesystem;

namespace {

const std::string kBinary = PIPETRACE_BINARY;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Run {
  int code = -1;
  std::string out, err;
};

// Runs `BINARY ARGS`, capturing stdout and stderr into files in `logs`.
Run run_binary(const std::string& binary, const std::string& args, const Scratch& logs) {
  const std::string out = logs / "stdout.txt", err = logs / "stderr.txt";
  const std::string cmd = quote(binary) + " " + args + " > " + quote(out) + " 2> " + quote(err);
  const int status = std::system(cmd.c_str());
  Run r;
  r.code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// Runs `pipetrace ARGS`, capturing stdout and stderr into files in `logs`.
Run pipetrace(const std::string& args, const Scratch& logs) {
  return run_binary(kBinary, args, logs);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), path << " cannot be opened");
  return nlohmann::json::parse(in);
}

}  // namespace
