#include "trace/recorder.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "frame/image_io.h"

namespace pt {
namespace {
constexpr const char* kNames[kStageCount] = {"world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"};

void check_finite(const ojson& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw std::logic_error("a trace value at " + where + " is not finite; this is a bug in pipetrace");
  if (j.is_structured())
    for (auto it = j.begin(); it != j.end(); ++it) check_finite(*it, where);
}
// One key per line at the top, and one line per element of a top-level array: a stage file
// with thousands of records stays readable, greppable and diffable line by line.
std::string dump_lines(const ojson& j) {
  if (!j.is_object()) return j.dump();
  std::string s = "{";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    s += first ? "\n " : ",\n ";
    first = false;
    s += ojson(it.key()).dump() + ": ";
    const ojson& v = it.value();
    if (v.is_array() && !v.empty() && v.front().is_structured()) {
      s += "[";
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ",\n  " : "\n  ") + v[i].dump();
      s += "\n ]";
    } else {
      s += v.dump();
    }
  }
  return s + "\n}";
}
}  // namespace

const char* stage_name(Stage s) { return kNames[int(s)]; }

std::optional<Stage> stage_from_name(const std::string& name) {
  for (int i = 0; i < kStageCount; ++i)
    if (name == kNames[i]) return Stage(i);
  return std::nullopt;
}

bool StageLog::pixel(int i, int j) const {
  if (!filter_.window) return true;
  const auto& w = *filter_.window;
  return i >= w[0] && i < w[2] && j >= w[1] && j < w[3];
}

bool StageLog::window_overlaps(int x0, int x1, int j) const {
  if (!filter_.window) return true;
  const auto& w = *filter_.window;
  return j >= w[1] && j < w[3] && x1 >= w[0] && x0 < w[2];
}

std::string StageLog::json_name() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d-%s", int(stage_) + 1, kNames[int(stage_)]);
  return buf;
}

void StageLog::count(size_t n) {
  entries_ += n;
  if (entries_ > kMaxTraceRecords)
    throw std::runtime_error(std::string("the ") + kNames[int(stage_)] + " stage would write more than " +
                             std::to_string(kMaxTraceRecords) + " records; narrow the trace with --polygons or --window");
}

void StageLog::add(ojson record) {
  count(1);
  records_.push_back(std::move(record));
}

ojson StageLog::depth_snapshot(const std::string& name, int w, int h, const std::vector<float>& z, double zlo, double zhi) {
  // Limited by pixels written, not files: a big image fills the disk with few snapshots.
  pixels_ += size_t(w) * h;
  if (files_.size() >= kMaxSnapshots || pixels_ > kMaxSnapshotPixels)
    throw std::runtime_error(std::string("the ") + kNames[int(stage_)] + " stage would write more than " +
                             std::to_string(kMaxSnapshots) + " snapshots or " + std::to_string(kMaxSnapshotPixels) +
                             " pixels of them; use --snapshot-every K (0: only the final one)");
  std::filesystem::create_directories(dir_ + "/" + json_name());
  const std::string rel = json_name() + "/" + name;
  write_depth_exr(dir_ + "/" + rel + ".exr", w, h, z);
  write_depth_png(dir_ + "/" + rel + ".png", w, h, z, zlo, zhi);
  files_.push_back(rel);
  return {{"exr", rel + ".exr"}, {"png", rel + ".png"}};
}

ojson StageLog::to_json() const {
  ojson j;
  j["pipetrace_trace"] = 1;
  j["stage"] = kNames[int(stage_)];
  for (auto it = header_.begin(); it != header_.end(); ++it) j[it.key()] = it.value();
  j["records"] = records_;
  return j;
}

Recorder::Recorder(std::string dir, TraceFilter filter) : dir_(std::move(dir)), filter_(std::move(filter)) {
  logs_.reserve(kStageCount);
  for (int i = 0; i < kStageCount; ++i) logs_.emplace_back(Stage(i), filter_, dir_);
}

ojson Recorder::filter_json() const {
  ojson stages = ojson::array();
  for (int i = 0; i < kStageCount; ++i)
    if (filter_.stages[i]) stages.push_back(kNames[i]);
  ojson j = {{"stages", stages}};
  j["polygons"] = filter_.polygons ? ojson(*filter_.polygons) : ojson("all");
  j["window"] = filter_.window ? ojson(*filter_.window) : ojson("all");
  j["snapshot_every"] = filter_.snapshot_every;
  return j;
}

StageLog* Recorder::stage(Stage s) {
  if (!on() || !filter_.stages[int(s)]) return nullptr;
  return &logs_[int(s)];
}

ojson Recorder::write_stages(const std::array<bool, kStageCount>& ran) {
  ojson list = ojson::array();
  for (int i = 0; i < kStageCount; ++i) {
    ojson entry;
    entry["stage"] = kNames[i];
    entry["ran"] = ran[i];
    if (!filter_.stages[i]) {
      entry["traced"] = false;
    } else {
      const StageLog& log = logs_[i];
      entry["traced"] = true;
      entry["file"] = log.json_name() + ".json";
      entry["records"] = log.records();
      write_json(dir_ + "/" + log.json_name() + ".json", log.to_json());
    }
    list.push_back(entry);
  }
  return list;
}

void write_json(const std::string& path, const ojson& j, bool pretty) {
  check_finite(j, path);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write (is the folder writable?)");
  out << (pretty ? j.dump(2) : dump_lines(j)) << '\n';
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace pt
