// A folder of a test's own under the system's temporary folder, removed at the end.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>

namespace {

struct Scratch {
  std::filesystem::path dir;
  explicit Scratch(const std::string& name) {
    dir = std::filesystem::temp_directory_path() /
          ("pipetrace-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string operator/(const std::string& rel) const { return (dir / rel).string(); }
  std::string str() const { return dir.string(); }
};

}  // namespace
