// Reading a trace folder back for `explain` (trace_files.h).
#include "cli/trace_files.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "scene/scene.h"

namespace pt::trace_files {

ojson read_trace_file(const std::string& dir, const std::string& name) {
  const std::string path = dir + "/" + name;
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

}  // namespace pt::trace_files
