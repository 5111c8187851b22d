// A trace folder read as untrusted input (issue 5's grader): the submission wrote it, so the
// grader opens only file names it builds itself (never a path taken from the trace), refuses
// symlinks and anything that is not a regular file, bounds every size before reading, refuses
// JSON nested deeper than the trace format ever is, and turns every problem into a message
// naming the file, never a crash.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "base/json.h"

namespace pt::grade {

struct FolderLimits {
  uint64_t max_json_bytes = uint64_t(256) << 20;  // one stage file
  uint64_t max_image_bytes = uint64_t(64) << 20;  // colour.png, depth.exr
  int max_depth = 64;                             // JSON nesting (the format needs 8)
};

class TraceFolder {
 public:
  TraceFolder(std::string dir, std::string label, FolderLimits limits = {});
  // Is `dir` a folder (not a symlink) holding a finished trace (a regular trace.json)? "" or why
  // not, naming the folder by its label.
  std::string check() const;
  // The parsed file `name` (a plain file name, no '/'), cached; nullptr and `error` set when it
  // is missing, a symlink, too large, not JSON or too deeply nested.
  const ojson* json(const std::string& name, std::string& error) const;
  // The raw bytes of `name`, bounded by `max_bytes`; "" and `error` set on any problem.
  std::string bytes(const std::string& name, uint64_t max_bytes, std::string& error) const;
  // A size in bytes of `name` if it is a regular file (not a symlink), else -1.
  int64_t size(const std::string& name) const;
  // How messages name the file `name`: "the submission's 03-cull.json". Never its path: the
  // grader's scratch folders are its own business, and a hidden scene's folder may name it.
  std::string where(const std::string& name) const { return "the " + label_ + "'s " + name; }
  const std::string& dir() const { return dir_; }
  const std::string& label() const { return label_; }
  const FolderLimits& limits() const { return limits_; }
  void set_limits(const FolderLimits& l) { limits_ = l; }

 private:
  std::string dir_, label_;
  FolderLimits limits_;
  mutable std::map<std::string, std::optional<ojson>> cache_;
  mutable std::map<std::string, std::string> errors_;
};

// Parses `text` as JSON after checking that no array or object is nested deeper than
// `max_depth`; "" or what is wrong.
std::string parse_bounded(const std::string& text, int max_depth, ojson& out);

// An image of the trace (colour.png: 8-bit RGB; depth.exr: float Z), read through a private
// copy so that OpenImageIO never opens a path the submission controls. Values as stored.
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // channels per pixel, row 0 at the top
};
// `width` x `height` is the size it must have; with width 0, any size up to `height` pixels.
std::string read_image(const TraceFolder& folder, const std::string& name,
                       const std::string& scratch_dir, int width, int height, Image& out);

}  // namespace pt::grade
