#include "trace/recorder.h"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "base/parallel.h"
#include "frame/image_io.h"

namespace pt {
namespace {

void check_finite(const ojson& j, const std::string& where) {
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw std::logic_error("a trace value at " + where +
                           " is not finite; this is a bug in pipetrace");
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
// A trace writes hundreds of pictures and snapshots, each allocating and freeing its buffers.
// glibc would hand the freed top of the heap back to the kernel after each one and fault it
// back in, page by page, for the next; and serve each buffer over 128 KiB by a fresh mmap.
// Keep freed memory for reuse instead (glibc only; elsewhere the defaults stay).
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the most glibc allows
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

// Encoding a z-buffer snapshot (EXR, then PNG) takes far longer than the depth test between two
// of them: with a snapshot after every polygon the trace would wait for the encoder. The
// snapshots go to worker threads instead, each a copy of the buffer, and each file is encoded
// as the calling thread would have done it: the bytes are the same.
class SnapshotWriter {
 public:
  // With one thread (PIPETRACE_THREADS=1, or one core) each snapshot is written at once.
  explicit SnapshotWriter(int threads) : max_queued_(2 * size_t(threads)) {
    for (int i = 0; i < (threads > 1 ? threads : 0); ++i) workers_.emplace_back([this] { work(); });
  }
  ~SnapshotWriter() {  // writes what is queued, then stops
    {
      std::unique_lock lock(mutex_);
      room_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || failed_; });
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  void add(std::string dir, std::string rel, int w, int h, std::vector<float> z, double zlo,
           double zhi) {
    Job job{std::move(dir), std::move(rel), w, h, std::move(z), zlo, zhi};
    if (workers_.empty()) return write(job);
    std::unique_lock lock(mutex_);
    // bounds the copies held
    room_.wait(lock, [&] { return queue_.size() < max_queued_ || failed_; });
    if (failed_) std::rethrow_exception(failed_);
    queue_.push_back(std::move(job));
    wake_.notify_one();
  }

  // Returns when every snapshot is on disk; rethrows the first write's failure.
  void finish() {
    std::unique_lock lock(mutex_);
    room_.wait(lock, [&] { return (queue_.empty() && busy_ == 0) || failed_; });
    if (failed_) std::rethrow_exception(failed_);
  }

 private:
  struct Job {
    std::string dir, rel;
    int w, h;
    std::vector<float> z;
    double zlo, zhi;
  };
  const size_t max_queued_;

  static void write(const Job& j) {
    write_depth_exr(j.dir + "/" + j.rel + ".exr", j.w, j.h, j.z);
    write_depth_png(j.dir + "/" + j.rel + ".png", j.w, j.h, j.z, j.zlo, j.zhi);
  }

  void work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      Job job = std::move(queue_.front());
      queue_.pop_front();
      ++busy_;
      room_.notify_all();
      lock.unlock();
      std::exception_ptr error;
      try {
        write(job);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      --busy_;
      if (error && !failed_) failed_ = error;
      room_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, room_;
  std::deque<Job> queue_;
  size_t busy_ = 0;
  bool stop_ = false;
  std::exception_ptr failed_;
  std::vector<std::thread> workers_;
};

std::string StageLog::json_name() const {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02d-%s", int(stage_) + 1, stage_name(stage_));
  return buf;
}

void StageLog::count(size_t n) {
  entries_ += n;
  if (entries_ > kMaxTraceRecords)
    throw std::runtime_error(std::string("the ") + stage_name(stage_) +
                             " stage would write more than " + std::to_string(kMaxTraceRecords) +
                             " records; narrow the trace with --polygons or --window");
}

void StageLog::add(ojson record) {
  count(1);
  records_.push_back(std::move(record));
}

std::string StageLog::depth_snapshot(const std::string& name, int w, int h,
                                     const std::vector<float>& z, double zlo, double zhi) {
  // Limited by pixels written, not files: a big image fills the disk with few snapshots.
  pixels_ += size_t(w) * h;
  if (files_.size() >= kMaxSnapshots || pixels_ > kMaxSnapshotPixels)
    throw std::runtime_error(std::string("the ") + stage_name(stage_) +
                             " stage would write more than " + std::to_string(kMaxSnapshots) +
                             " snapshots or " + std::to_string(kMaxSnapshotPixels) +
                             " pixels of them; use --snapshot-every K (0: only the final one)");
  std::filesystem::create_directories(dir_ + "/" + json_name());
  const std::string rel = json_name() + "/" + name;
  if (writer_) {
    writer_->add(dir_, rel, w, h, z, zlo, zhi);
  } else {
    write_depth_exr(dir_ + "/" + rel + ".exr", w, h, z);
    write_depth_png(dir_ + "/" + rel + ".png", w, h, z, zlo, zhi);
  }
  files_.push_back(rel);
  return rel;
}

ojson StageLog::to_json() const {
  ojson j;
  j["pipetrace_trace"] = 1;
  j["stage"] = stage_name(stage_);
  for (auto it = header_.begin(); it != header_.end(); ++it) j[it.key()] = it.value();
  j["records"] = records_;
  return j;
}

Recorder::Recorder(std::string dir, TraceFilter filter)
    : dir_(std::move(dir)), filter_(std::move(filter)) {
  keep_freed_memory();
  if (!kTracing)
    throw std::runtime_error(
        "this pipetrace was built with PIPETRACE_TRACING=OFF, to measure what tracing costs, and cannot trace; "
        "build it with the default (cmake -DPIPETRACE_TRACING=ON)");
  snapshots_ = std::make_unique<SnapshotWriter>(pipeline_threads());
  logs_.reserve(kStageCount);
  for (int i = 0; i < kStageCount; ++i)
    logs_.emplace_back(Stage(i), filter_, dir_, snapshots_.get());
}

Recorder::Recorder() = default;
Recorder::~Recorder() = default;

ojson Recorder::filter_json() const {
  ojson stages = ojson::array();
  for (int i = 0; i < kStageCount; ++i)
    if (filter_.stages[i]) stages.push_back(stage_name(Stage(i)));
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

ojson Recorder::write_stages(const std::array<bool, kStageCount>& reduced) {
  if (snapshots_) snapshots_->finish();
  ojson list = ojson::array();
  for (int i = 0; i < kStageCount; ++i) {
    ojson entry;
    entry["stage"] = stage_name(Stage(i));
    entry["work"] = reduced[i] ? "reduced" : "full";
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
