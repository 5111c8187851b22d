#include "base/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

namespace pt {
namespace {

std::atomic<int> g_threads{0};   // 0: the default
std::atomic<size_t> g_grain{0};  // 0: each split's own

int default_threads() {
  if (const char* env = std::getenv("PIPETRACE_THREADS")) {
    const int n = std::atoi(env);
    if (n >= 1) return std::min(n, 64);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

thread_local bool t_worker = false;  // this thread is one of the pool's

// Threads started once, that take parts of one run_on_workers call at a time.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  void run(int parts, const std::function<void(int)>& part) {
    std::unique_lock one_at_a_time(running_, std::try_to_lock);
    if (t_worker || !one_at_a_time) {  // nested, or another thread's parts are running
      for (int k = 0; k < parts; ++k) part(k);
      return;
    }
    {
      std::lock_guard lock(mutex_);
      while (int(workers_.size()) < parts - 1) workers_.emplace_back([this] { work(); });
      job_ = &part, parts_ = parts, next_ = 1, pending_ = parts - 1;
    }
    wake_.notify_all();
    part(0);
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void work() {
    t_worker = true;
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (job_ && next_ < parts_); });
      if (stop_) return;
      const int k = next_++;
      const std::function<void(int)>& part = *job_;
      lock.unlock();
      part(k);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex running_;  // held by the thread whose parts are running
  std::mutex mutex_;    // guards what follows
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  int parts_ = 0, next_ = 0, pending_ = 0;
  bool stop_ = false;
};

}  // namespace

void run_on_workers(int parts, const std::function<void(int)>& part) {
  static Pool pool;
  pool.run(parts, part);
}

int pipeline_threads() {
  const int n = g_threads.load();
  return n > 0 ? n : default_threads();
}

void set_pipeline_threads(int n) { g_threads.store(std::max(0, n)); }

void set_split_grain(size_t grain) { g_grain.store(grain); }

Split split(size_t n, size_t grain, bool serial) {
  Split s;
  s.n = n;
  if (serial) return s;
  if (const size_t g = g_grain.load()) grain = g;
  const size_t most = std::max<size_t>(1, n / std::max<size_t>(1, grain));
  s.parts = int(std::min<size_t>(size_t(pipeline_threads()), most));
  return s;
}

}  // namespace pt
