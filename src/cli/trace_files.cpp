// Reading a trace folder back for `explain` (trace_files.h).
#include "cli/trace_files.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "scene/scene.h"

namespace pt::trace_files {

// A trace file larger than this is not one pipetrace wrote for a scene explain can answer about.
constexpr std::uintmax_t kLargestTraceFile = std::uintmax_t(1) << 30;

ojson read_trace_file(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
  // Only the trace's own regular files: a link could lead anywhere, and a device or a pipe
  // would never end.
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(path + ": not a regular file (a link, a folder or a device); a trace " +
                     "folder holds the files pipetrace wrote; trace the scene again");
  if (!ec && std::filesystem::is_regular_file(status) &&
      std::filesystem::file_size(path, ec) > kLargestTraceFile)
    throw InputError(path + ": larger than 1 GB, more than explain reads");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path + ": missing; is " + dir +
                     " a finished trace (written by pipetrace trace)?");
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    return ojson::parse(ss.str());
  } catch (const std::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

std::string stage_file(Stage s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d-%s.json", int(s) + 1, stage_name(s));
  return buf;
}

bool traced(const ojson& manifest, Stage s) {
  for (const ojson& e : manifest.value("stages", ojson::array()))
    if (e.is_object() && e.value("stage", "") == stage_name(s)) return e.value("traced", false);
  return false;
}

bool holds_every_span(const ojson& manifest, int W, int H) {
  const ojson filter = manifest.value("trace_filter", ojson::object());
  const ojson window = filter.value("window", ojson("all"));
  return filter.value("polygons", ojson("all")) == "all" &&
         (window == "all" || window == ojson::array({0, 0, W, H}));
}

const ojson& get(const ojson& j, const char* key) {
  static const ojson null;
  return j.is_object() && j.contains(key) ? j[key] : null;
}

std::string num(const ojson& v) {
  if (v.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  if (v.is_array()) {
    std::string s = "[";
    for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + num(v[k]);
    return s + "]";
  }
  return v.dump();
}

std::vector<std::pair<double, double>> snapped_outline(const ojson& snapped) {
  std::vector<std::pair<double, double>> v;
  if (snapped.is_array())
    for (const ojson& p : snapped)
      if (p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number())
        v.push_back({p[0].get<double>() / 256, p[1].get<double>() / 256});
  return v;
}

NearestEdge nearest_edge(const std::vector<std::pair<double, double>>& v, double x, double y) {
  NearestEdge best{0, std::numeric_limits<double>::infinity()};
  for (size_t k = 0; k < v.size(); ++k) {
    const auto [ax, ay] = v[k];
    const auto [bx, by] = v[(k + 1) % v.size()];
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(x - (ax + t * dx), y - (ay + t * dy));
    if (d < best.distance) best = {k, d};
  }
  return best;
}

}  // namespace pt::trace_files
