#include "grade/folder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "frame/image_io.h"

namespace pt::grade {
namespace {

namespace fs = std::filesystem;

bool plain_name(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

// `text` with every `path` in it written as `name` (OpenImageIO's messages name the file they
// read).
std::string without(std::string text, const std::string& path, const std::string& name) {
  for (size_t at = text.find(path); at != std::string::npos; at = text.find(path, at + name.size()))
    text.replace(at, path.size(), name);
  return text;
}

// nlohmann's what() without its "[json.exception.parse_error.101] parse error ": "at line 1, column
// 1: syntax error ...".
std::string parse_reason(const std::string& what) {
  const size_t at = what.find(" at line ");
  return at == std::string::npos ? what : what.substr(at + 1);
}

std::string human_bytes(uint64_t n) {
  return n >= (uint64_t(1) << 20) ? std::to_string(n >> 20) + " MiB" : std::to_string(n) + " bytes";
}

}  // namespace

TraceFolder::TraceFolder(std::string dir, std::string label, FolderLimits limits)
    : dir_(std::move(dir)), label_(std::move(label)), limits_(limits) {}

std::string TraceFolder::check() const {
  struct stat st {};
  const std::string folder = "the " + label_ + "'s trace folder";
  if (::lstat(dir_.c_str(), &st) != 0) return folder + ": no such folder";
  if (S_ISLNK(st.st_mode)) return folder + ": is a symlink; give the trace folder itself";
  if (!S_ISDIR(st.st_mode)) return folder + ": is not a folder";
  if (size("trace.json") < 0)
    return folder +
           ": has no trace.json, so it is not a finished trace (the run stopped before the end, or this is not a trace folder)";
  return "";
}

int64_t TraceFolder::size(const std::string& name) const {
  if (!plain_name(name)) return -1;
  struct stat st {};
  const std::string path = dir_ + "/" + name;
  if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return -1;
  return int64_t(st.st_size);
}

std::string TraceFolder::bytes(const std::string& name, uint64_t max_bytes,
                               std::string& error) const {
  error.clear();
  const std::string path = dir_ + "/" + name;
  if (!plain_name(name)) {
    error = name + ": not a plain file name";
    return "";
  }
  // O_NOFOLLOW: a symlink, even one swapped in after a check, is refused by the kernel itself.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    error = where(name) + (errno == ELOOP ? ": is a symlink; a trace holds only regular files"
                           : errno == ENOENT
                               ? ": missing"
                               : std::string(": cannot be opened: ") + std::strerror(errno));
    return "";
  }
  struct stat st {};
  std::string out;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = where(name) + ": is not a regular file";
  } else if (uint64_t(st.st_size) > max_bytes) {
    error = where(name) + ": is " + human_bytes(uint64_t(st.st_size)) +
            ", more than the grader reads (" + human_bytes(max_bytes) + ")";
  } else {
    out.resize(size_t(st.st_size));
    size_t got = 0;
    while (got < out.size()) {
      const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
      if (n <= 0) break;
      got += size_t(n);
    }
    out.resize(got);  // a file that shrank while being read is read as it is
  }
  ::close(fd);
  if (!error.empty()) out.clear();
  return out;
}

std::string parse_bounded(const std::string& text, int max_depth, ojson& out) {
  // nlohmann's parser is iterative, but destroying and walking a deep tree is not: count first.
  int depth = 0;
  bool in_string = false, escaped = false;
  size_t line = 1;
  for (char c : text) {
    if (c == '\n') ++line;
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        return "is nested deeper than " + std::to_string(max_depth) + " levels (line " +
               std::to_string(line) + ")";
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    out = ojson::parse(text);
  } catch (const ojson::parse_error& e) {
    return "is not valid JSON " + parse_reason(e.what());
  } catch (const std::exception& e) {
    return std::string("is not valid JSON: ") + e.what();
  }
  return "";
}

const ojson* TraceFolder::json(const std::string& name, std::string& error) const {
  auto it = cache_.find(name);
  if (it == cache_.end()) {
    std::string why;
    std::string text = bytes(name, limits_.max_json_bytes, why);
    std::optional<ojson> parsed;
    if (why.empty()) {
      ojson j;
      why = parse_bounded(text, limits_.max_depth, j);
      if (!why.empty())
        why = where(name) + " " + why;
      else if (!j.is_object())
        why = where(name) + " is JSON but not an object, as every trace file is";
      else
        parsed = std::move(j);
    }
    it = cache_.emplace(name, std::move(parsed)).first;
    errors_[name] = why;
  }
  error = errors_[name];
  return it->second ? &*it->second : nullptr;
}

std::string read_image(const TraceFolder& folder, const std::string& name,
                       const std::string& scratch_dir, int width, int height, Image& out) {
  std::string error;
  const std::string data = folder.bytes(name, folder.limits().max_image_bytes, error);
  if (!error.empty()) return error;
  // A private copy, named by the grader, in the grader's own folder: OpenImageIO then opens a
  // path no submission chose, and it stays the same file while it is read.
  const std::string copy = scratch_dir + "/private-" + folder.label() + "-" + name;
  {
    std::ofstream o(copy, std::ios::binary | std::ios::trunc);
    o.write(data.data(), std::streamsize(data.size()));
    if (!o)
      return folder.where(name) +
             ": the grader cannot write its private copy (its scratch folder is full or gone)";
  }
  int w = 0, h = 0;
  std::vector<float> rgb;
  const std::string why =
      read_rgb_image(copy, width ? (long long)width * height : (long long)height, w, h, rgb);
  std::error_code ec;
  fs::remove(copy, ec);
  if (!why.empty()) return folder.where(name) + ": " + without(why, copy, name);
  if (width && (w != width || h != height))
    return folder.where(name) + ": is " + std::to_string(w) + " x " + std::to_string(h) +
           ", but the image is " + std::to_string(width) + " x " + std::to_string(height);
  out.width = w, out.height = h, out.channels = 3, out.pixels = std::move(rgb);
  return "";
}

}  // namespace pt::grade
