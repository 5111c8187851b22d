#include "cli/output.h"

#include <cstdio>
#include <filesystem>
#include <regex>

#include "frame/image_module.h"
#include "scene/scene.h"
#include "trace/recorder.h"

namespace pt {
namespace {

namespace fs = std::filesystem;

bool stage_name_with_number(const std::string& name, const std::string& suffix) {
  for (int s = 0; s < kStageCount; ++s) {
    char prefix[8];
    std::snprintf(prefix, sizeof prefix, "%02d-", s + 1);
    if (name == std::string(prefix) + stage_name(Stage(s)) + suffix) return true;
  }
  return false;
}

// Is this entry something pipetrace writes? A folder is, only if everything in it is: a
// student's notes left in a frame's folder or a stage's folder keep the whole output safe.
bool ours(const fs::path& entry, bool in_stage_folder) {
  const std::string name = entry.filename().string();
  std::error_code ec;
  if (fs::is_symlink(entry, ec)) return false;
  if (fs::is_directory(entry, ec)) {
    const bool frame = std::regex_match(name, std::regex("frame-[0-9]+"));
    if (!frame && !stage_name_with_number(name, "")) return false;
    for (const auto& e : fs::directory_iterator(entry))
      if (!ours(e.path(), !frame)) return false;
    return true;
  }
  // snapshots, pictures
  if (in_stage_folder) return std::regex_match(name, std::regex("[A-Za-z0-9_-]+\\.(png|exr)"));
  static const char* kFiles[] = {"trace.json",    "colour.png",     "depth.exr",     "depth.png",
                                 "resolved.png",  "animation.json", "animation.gif", "frames.json",
                                 "accuracy.json", "accuracy.svg",   "reference.png"};
  for (const char* f : kFiles)
    if (name == f) return true;
  static const std::regex accuracy_image(
      "(error-)?(baseline|(shading|interpolation|arithmetic|samples|tessellation|depth)-[a-z0-9]+)\\.png");
  return std::regex_match(name, std::regex("frame-[0-9]+\\.png")) ||
         stage_name_with_number(name, ".json") || std::regex_match(name, accuracy_image);
}

}  // namespace

void prepare_output(const std::string& dir) {
  // Every command with an output folder writes images: without the image module it stops
  // here, before the folder is touched, rather than after half a trace.
  image_module();
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw InputError(dir + ": exists and is not a folder; choose another -o");
    for (const auto& entry : fs::directory_iterator(dir))
      if (!ours(entry.path(), false))
        throw InputError(
            dir + ": holds " + entry.path().filename().string() +
            ", which pipetrace did not write (or which holds something it did not write); choose an empty or new folder");
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the folder: " + ec.message());
}

}  // namespace pt
