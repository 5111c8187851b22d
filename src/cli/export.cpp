// `pipetrace export DIR FILE.html` (export.h). The file is the viewer's template (one page, its
// script and styles inline, KaTeX's fonts as data: URLs) with the trace in a JSON data block the
// viewer reads instead of a folder (web/app/js/embedded.js).
#include "cli/export.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "base/json.h"
#include "cli/explain.h"
#include "cli/view.h"
#include "frame/image_module.h"
#include "scene/scene.h"

namespace pt {
namespace {

namespace fs = std::filesystem;

// Where the template (web/export/build.mjs) puts the trace.
constexpr std::string_view kMarker = "<!--pipetrace:trace-->";
constexpr std::string_view kOpen = R"(<script type="application/json" id="pipetrace-embedded">)";
constexpr std::string_view kClose = "</script>";
constexpr std::string_view kDataURL = "data:image/png;base64,";

// The names the viewer reads (web/app/js/load.js): the manifest, the stage files, the frame and
// other top-level pictures, and each stage folder's pictures (its own and the z-buffer's
// snapshots). Nothing else in the folder goes into the file.
const std::regex kStageFile("0[1-8]-[a-z]+\\.json");
const std::regex kPicture("[A-Za-z0-9_-]+\\.png");
const std::regex kStageFolder("0[2-8]-[a-z]+");

// PIPETRACE_EXPORT_TEMPLATE if set; else viewer-export.html beside this executable (the build
// folder makes it there), or in the viewer's folder (a student kit's web/); else the build
// folder pipetrace was built in.
std::string template_path() {
  if (const char* env = std::getenv("PIPETRACE_EXPORT_TEMPLATE")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& p : {ec ? fs::path() : exe.parent_path() / "viewer-export.html",
                            fs::path(web_dir()) / "viewer-export.html"})
    if (!p.empty() && fs::is_regular_file(p, ec)) return p.string();
  return PIPETRACE_EXPORT_TEMPLATE;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A regular file (not a link, which could lead out of the folder).
bool plain_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(p, ec));
}

std::string megabytes(std::int64_t bytes) {
  std::ostringstream ss;
  ss.precision(bytes < (10 << 20) ? 2 : 3);
  ss << double(bytes) / double(1 << 20) << " MB";
  return ss.str();
}

// A folder's name need not be UTF-8: such bytes are written as U+FFFD rather than refused.
std::string dump(const ojson& j) { return j.dump(-1, ' ', false, ojson::error_handler_t::replace); }

// JSON in an HTML data block: a "<" could start "</script" or "<!--", so every one is written
// as \u003c (it only ever occurs inside strings).
std::string html_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) c == '<' ? out += "\\u003c" : out += c;
  return out;
}

void refuse_other_folders(const fs::path& dir) {
  if (plain_file(dir / "trace.json")) return;
  if (plain_file(dir / "animation.json"))
    throw InputError(dir.string() +
                     ": an animation's folder holds one trace per frame; export one frame, e.g. "
                     "pipetrace export " +
                     (dir / "frame-0000").string() + " FILE.html");
  if (plain_file(dir / "accuracy.json"))
    throw InputError(dir.string() +
                     ": an accuracy study is not a trace and is not exported; open it with "
                     "pipetrace view " +
                     dir.string());
  throw InputError(dir.string() +
                   ": has no trace.json, so it is not a finished trace; run pipetrace trace SCENE "
                   "-o " +
                   dir.string() + " first");
}

// The trace's JSON files, each parsed (a broken one is refused here, not in the browser).
ojson json_files(const fs::path& dir, std::int64_t limit) {
  ojson files = ojson::object();
  std::vector<std::string> names{"trace.json"};
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, kStageFile)) names.push_back(name);
  }
  std::sort(names.begin() + 1, names.end());
  for (const std::string& name : names) {
    const fs::path path = dir / name;
    if (!plain_file(path))
      throw InputError(path.string() + ": not a regular file (a link?); export takes only the " +
                       "files pipetrace wrote; trace the scene again");
    if (std::int64_t(fs::file_size(path)) > limit)
      throw InputError(path.string() + ": " + megabytes(std::int64_t(fs::file_size(path))) +
                       " on its own, more than the file's limit of " + megabytes(limit) +
                       "; trace fewer stages (--stages), polygons (--polygons) or pixels "
                       "(--window), or raise pipetrace export's --limit-mb");
    try {
      files[name] = ojson::parse(read_file(path));
    } catch (const ojson::exception& e) {
      throw InputError(path.string() + ": not valid JSON (" + e.what() +
                       "); trace the scene again");
    }
  }
  return files;
}

struct Picture {
  std::string name;  // relative to the trace folder, as the viewer asks for it
  fs::path path;
  std::int64_t bytes;
};

// The names each stage file lists as its own pictures ("pictures": [{"file": ...}]).
std::vector<std::string> stage_pictures(const ojson& files) {
  std::vector<std::string> names;
  for (const auto& [name, data] : files.items())
    if (name != "trace.json" && data.is_object() && data.contains("pictures") &&
        data["pictures"].is_array())
      for (const ojson& p : data["pictures"])
        if (p.is_object() && p.contains("file") && p["file"].is_string())
          names.push_back(p["file"].get<std::string>());
  return names;
}

// Every picture the viewer may show, most needed first: the top-level ones (the frame), each
// stage's own, the last z-buffer snapshot (final.png), then the other snapshots in order.
std::vector<Picture> pictures_by_need(const fs::path& dir, const ojson& files) {
  std::vector<Picture> all;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, kPicture) && plain_file(e.path()))
      all.push_back({name, e.path(), std::int64_t(fs::file_size(e.path()))});
    if (!std::regex_match(name, kStageFolder) || !fs::is_directory(fs::symlink_status(e.path())))
      continue;
    for (const auto& f : fs::directory_iterator(e.path())) {
      const std::string inner = f.path().filename().string();
      if (std::regex_match(inner, kPicture) && plain_file(f.path()))
        all.push_back({name + "/" + inner, f.path(), std::int64_t(fs::file_size(f.path()))});
    }
  }
  const std::vector<std::string> own = stage_pictures(files);
  auto rank = [&](const Picture& p) {
    if (p.name.find('/') == std::string::npos) return 0;
    if (std::find(own.begin(), own.end(), p.name) != own.end()) return 1;
    return p.name.ends_with("/final.png") ? 2 : 3;
  };
  std::sort(all.begin(), all.end(), [&](const Picture& a, const Picture& b) {
    return std::pair(rank(a), a.name) < std::pair(rank(b), b.name);
  });
  return all;
}

// explain --polygon's answer for each polygon, for the viewer's "why" panel (the file has no
// server to ask). Each answer reads the trace again, so only for a scene of a lesson's size.
constexpr size_t kMostExplained = 256;

ojson polygon_answers(const std::string& dir, const ojson& files) {
  const ojson* cull = files.contains("03-cull.json") ? &files["03-cull.json"] : nullptr;
  const ojson records =
      cull && cull->is_object() ? cull->value("records", ojson::array()) : ojson::array();
  if (records.size() > kMostExplained)
    return {{"why", "the trace has " + std::to_string(records.size()) +
                        " polygons, more than the " + std::to_string(kMostExplained) +
                        " an exported file explains; run pipetrace " + "explain DIR --polygon N"}};
  ojson answers = ojson::object();
  for (const ojson& r : records)
    if (r.is_object() && r.contains("polygon") && r["polygon"].is_number_unsigned()) {
      const int64_t n = r["polygon"].get<int64_t>();
      try {
        answers[std::to_string(n)] = explain_polygon_json(dir, n);
      } catch (const InputError& e) {
        answers[std::to_string(n)] = {{"error", e.what()}};
      }
    }
  return {{"polygons", answers}};
}

// What a picture adds to the data block: "NAME":"data:image/png;base64,...", and its comma.
std::int64_t picture_cost(const Picture& p) {
  return std::int64_t(p.name.size() + kDataURL.size()) + 6 + 4 * ((p.bytes + 2) / 3);
}

}  // namespace

ExportSummary export_trace(const std::string& dir_name, const std::string& file,
                           std::int64_t limit) {
  std::error_code ec;
  if (!fs::is_directory(dir_name, ec))
    throw InputError(dir_name +
                     ": no such trace folder; give the folder written by pipetrace "
                     "trace -o");
  const fs::path dir = fs::canonical(dir_name);
  refuse_other_folders(dir);
  const std::string page = template_path();
  if (!plain_file(page))
    throw InputError(page +
                     ": the viewer's export template is missing; build pipetrace with the web "
                     "viewer's packages installed (tools/setup runs npm ci in web/ and builds)");
  const std::string html = read_file(page);
  const size_t at = html.find(kMarker);
  if (at == std::string::npos || html.find(kMarker, at + 1) != std::string::npos)
    throw InputError(page + ": not the viewer's export template (it must hold " +
                     std::string(kMarker) + " once); build pipetrace again");

  ojson block = {{"pipetrace_export", 1},       {"source", dir_name},
                 {"limit_bytes", limit},        {"files", json_files(dir, limit)},
                 {"pictures", ojson::object()}, {"left_out", ojson::array()}};
  // Answers name the folder as it was given: the file may go to someone else.
  block["explain"] = polygon_answers(dir_name, block["files"]);
  const std::vector<Picture> pictures = pictures_by_need(dir, block["files"]);
  // Everything but the pictures, with room for every picture's name in left_out.
  std::int64_t used = std::int64_t(html.size() - kMarker.size() + kOpen.size() + kClose.size() +
                                   html_safe(dump(block)).size());
  for (const Picture& p : pictures) used += std::int64_t(p.name.size()) + 3;
  if (used > limit)
    throw InputError(dir_name + ": its trace is " + megabytes(used) +
                     " without its pictures, more than the file's limit of " + megabytes(limit) +
                     "; trace fewer stages (--stages), polygons (--polygons) or pixels "
                     "(--window), or raise pipetrace export's --limit-mb");

  ExportSummary summary;
  for (const Picture& p : pictures) {
    if (used + picture_cost(p) > limit) {
      block["left_out"].push_back(p.name);
      ++summary.left_out;
      continue;
    }
    used += picture_cost(p);
    block["pictures"][p.name] = std::string(kDataURL) + image_module().base64(read_file(p.path));
    ++summary.pictures;
  }

  // Never over the trace's own files.
  const fs::path parent = fs::weakly_canonical(fs::absolute(file).parent_path(), ec);
  if (!ec && std::mismatch(dir.begin(), dir.end(), parent.begin(), parent.end()).first == dir.end())
    throw InputError(file + ": inside the trace folder " + dir_name +
                     "; write the file beside it, e.g. " +
                     (dir.parent_path() / "trace.html").string());
  const std::string out = html.substr(0, at) + std::string(kOpen) + html_safe(dump(block)) +
                          std::string(kClose) + html.substr(at + kMarker.size());
  std::ofstream of(file, std::ios::binary);
  if (!of)
    throw InputError(file +
                     ": cannot be written (does its folder exist?); give a path such as "
                     "out/trace.html");
  of << out;
  if (!of.flush()) throw InputError(file + ": writing it failed (is the disk full?)");
  summary.bytes = std::int64_t(out.size());
  return summary;
}

}  // namespace pt
