#include "grade/sandbox.h"

#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace pt::grade {

namespace fs = std::filesystem;

RunAs run_as_user(const std::string& user) {
  RunAs r;
  if (::geteuid() != 0) {
    r.uid = ::geteuid(), r.gid = ::getegid();
    const passwd* pw = ::getpwuid(r.uid);
    r.name = pw ? pw->pw_name : std::to_string(r.uid);
    return r;
  }
  r.drop = true;
  const std::string name = user.empty() ? "nobody" : user;
  if (const passwd* pw = ::getpwnam(name.c_str())) {
    r.uid = pw->pw_uid, r.gid = pw->pw_gid, r.name = name;
  } else if (!name.empty() &&
             std::all_of(name.begin(), name.end(),
                         [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }) &&
             name.size() < 10) {
    r.uid = uid_t(std::stoul(name));
    const passwd* byid = ::getpwuid(r.uid);
    r.gid = byid ? byid->pw_gid : gid_t(r.uid);
    r.name = "uid " + name;
  } else if (user.empty()) {
    r.uid = 65534, r.gid = 65534, r.name = "uid 65534";  // no user named nobody: its usual number
  } else {
    throw InputError(
        "--run-as " + user +
        ": no such user on this machine; give an existing unprivileged user (nobody, or a number)");
  }
  if (r.uid == 0)
    throw InputError("--run-as " + name +
                     ": that is root; the submission must run as an unprivileged user");
  // Group 0 reads what root's group may: root's files are not all 0700.
  if (r.gid == 0)
    throw InputError(
        "--run-as " + name +
        ": its group is root's (gid 0); the submission must run as an unprivileged user and group");
  return r;
}

namespace {

// May `user` do `want` (a mask of R_OK, W_OK, X_OK) to what `st` describes? By its mode bits,
// with no supplementary groups (the child drops them).
bool allowed(const struct stat& st, const RunAs& user, int want) {
  int bits = st.st_mode & 07;
  if (st.st_uid == user.uid)
    bits = (st.st_mode >> 6) & 07;
  else if (st.st_gid == user.gid)
    bits = (st.st_mode >> 3) & 07;
  return (bits & want) == want;
}

std::string octal(mode_t m) {
  char b[8];
  std::snprintf(b, sizeof b, "%04o", unsigned(m & 07777));
  return b;
}

}  // namespace

std::string unreachable(const fs::path& path, const RunAs& user, bool run) {
  if (!user.drop) return "";
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  struct stat st {};
  for (fs::path up = p.parent_path();; up = up.parent_path()) {
    if (::stat(up.c_str(), &st) != 0)
      return up.string() + ": cannot be examined: " + std::strerror(errno);
    if (!allowed(st, user, X_OK))
      return "the user " + user.name + " cannot pass through the folder " + up.string() +
             " (mode " + octal(st.st_mode) + ")";
    if (up == up.root_path() || up.empty()) break;
  }
  if (::stat(p.c_str(), &st) != 0)
    return p.string() + ": cannot be examined: " + std::strerror(errno);
  if (!allowed(st, user, run ? R_OK | X_OK : R_OK))
    return "the user " + user.name + " cannot " + (run ? "read and run " : "read ") + p.string() +
           " (mode " + octal(st.st_mode) + ")";
  return "";
}

void make_private_folder(const std::string& dir, const RunAs& user) {
  if (::mkdir(dir.c_str(), 0700) != 0)
    throw std::runtime_error(dir + ": cannot make this folder: " + std::strerror(errno));
  if (user.drop && ::chown(dir.c_str(), user.uid, user.gid) != 0)
    throw std::runtime_error(dir + ": cannot hand this folder to " + user.name + ": " +
                             std::strerror(errno));
}

namespace {

// The files a scene names (an object's "mesh", a texture's "file") by a relative path that stays
// inside the scene's folder.
void named_files(const nlohmann::json& j, std::vector<fs::path>& out) {
  auto keep = [&](const nlohmann::json& v) {
    if (!v.is_string()) return;
    const fs::path p = v.get<std::string>();
    if (p.empty() || p.is_absolute()) return;
    for (const fs::path& part : p)
      if (part == "..") return;
    if (out.size() < 1000) out.push_back(p);
  };
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "mesh") keep(it.value());
      if (it.key() == "texture" && it.value().is_object() && it.value().contains("file"))
        keep(it.value()["file"]);
      named_files(it.value(), out);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) named_files(v, out);
  }
}

}  // namespace

std::string stage_scene(const fs::path& scene, const std::string& dir, const std::string& name) {
  std::error_code ec;
  const std::string copy = dir + "/" + name + ".json";
  fs::copy_file(scene, copy, fs::copy_options::overwrite_existing, ec);
  if (ec)
    throw InputError(scene.string() +
                     ": cannot copy this scene for the submission: " + ec.message());
  std::ifstream in(scene, std::ios::binary);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  std::vector<fs::path> files;
  named_files(j, files);  // a scene that is not JSON names nothing: the reference refuses it
  for (const fs::path& f : files) {
    const fs::path from = scene.parent_path() / f, to = fs::path(dir) / f;
    if (!fs::is_regular_file(from, ec)) continue;  // missing: the reference says so, naming it
    fs::create_directories(to.parent_path(), ec);
    fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw InputError(from.string() + ": cannot copy this file of the scene " + scene.string() +
                       " for the submission: " + ec.message());
  }
  return copy;
}

}  // namespace pt::grade
