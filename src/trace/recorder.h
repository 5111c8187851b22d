// The recorder every stage is handed. A stage asks once whether its stage is traced
// (`stage()` returns nullptr when not) and then adds records; it never writes files itself.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "base/json.h"
#include "base/stage.h"
#include "trace/filter.h"

namespace pt {

// Limits that keep a trace from filling the disk; past them the trace is refused, not cut.
constexpr size_t kMaxTraceRecords = 2'000'000;
constexpr size_t kMaxSnapshots = 2000;
constexpr size_t kMaxSnapshotPixels = size_t(1) << 30;  // about 4 GiB of float depths

class SnapshotWriter;  // recorder.cpp: writes z-buffer snapshots on other threads

class StageLog {
 public:
  // `writer`: where snapshots go to be written (none: written at once, on this thread).
  StageLog(Stage s, const TraceFilter& f, std::string dir, SnapshotWriter* writer = nullptr)
      : stage_(s), filter_(f), dir_(std::move(dir)), writer_(writer) {}
  bool polygon(uint32_t id) const { return filter_.polygon(id); }
  const TraceFilter& filter() const { return filter_; }

  void set(const std::string& key, ojson value) { header_[key] = std::move(value); }
  void add(ojson record);
  void count(size_t n);  // n more entries nested in a record (e.g. fragments): they count too
  // A picture of the z-buffer beside this stage's JSON, as EXR (raw depths) and PNG (grey:
  // zlo white, zhi dark, empty black); returns their path relative to the trace folder, without
  // the .exr and .png (snapshot_json names both). The files are written from a copy of z,
  // perhaps on another thread, by the time Recorder::write_stages returns.
  std::string depth_snapshot(const std::string& name, int w, int h, const std::vector<float>& z,
                             double zlo, double zhi);

  Stage stage() const { return stage_; }
  ojson to_json() const;
  size_t records() const { return records_.size(); }
  std::string json_name() const;

 private:
  Stage stage_;
  const TraceFilter& filter_;
  std::string dir_;
  SnapshotWriter* writer_;
  ojson header_ = ojson::object();
  ojson records_ = ojson::array();
  std::vector<std::string> files_;
  size_t entries_ = 0, pixels_ = 0;
};

class Recorder {
 public:
  Recorder();  // records nothing: the untraced render
  Recorder(std::string dir, TraceFilter filter);
  ~Recorder();
  Recorder(const Recorder&) = delete;  // each StageLog refers to this recorder's filter
  Recorder& operator=(const Recorder&) = delete;
  bool on() const { return !dir_.empty(); }
  StageLog* stage(Stage s);
  const std::string& dir() const { return dir_; }
  ojson filter_json() const;  // what this trace was narrowed to, for the manifest
  // Finishes writing the snapshots, then writes every stage's JSON; the manifest (trace.json)
  // is written last by the caller.
  // `reduced`: the stages whose work the plan reduced (Plan::left_out).
  ojson write_stages(const std::array<bool, kStageCount>& reduced);

 private:
  std::string dir_;
  TraceFilter filter_;
  std::unique_ptr<SnapshotWriter> snapshots_;
  std::vector<StageLog> logs_;
};

// The two files of a depth snapshot, {"exr": ..., "png": ...}, from the path depth_snapshot
// returned.
inline ojson snapshot_json(const std::string& rel) {
  return {{"exr", rel + ".exr"}, {"png", rel + ".png"}};
}

// Writes JSON deterministically: keys in insertion order, a final newline; one record per line
// unless `pretty` (indented, for the manifest). Refuses NaN and infinity (nlohmann would write
// them as null).
void write_json(const std::string& path, const ojson& j, bool pretty = false);

}  // namespace pt
