// Splitting a stage's work across the machine's cores, for untraced runs. A traced stage runs
// on one thread, since its records must come out in draw order.
//
// A split gives each thread one contiguous range of the work (polygons or vertices), and every
// part writes only its own outputs, computed exactly as one
// thread would compute them: nothing depends on the number of threads (tests/test_threads.cpp
// renders with 1, 2 and 3 and compares every byte).
#pragma once
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <vector>

namespace pt {

// The threads a stage may use: PIPETRACE_THREADS from the environment if set (1: serial),
// else the hardware's count; set_pipeline_threads overrides both (0: back to the default).
int pipeline_threads();
void set_pipeline_threads(int n);

// For tests: every split as if each stage's grain were `grain` (0: each stage's own again), so
// that a small scene exercises every split that a large one would make.
void set_split_grain(size_t grain);

// [0, n) cut into `parts` contiguous ranges, part k being [begin(k), end(k)).
struct Split {
  int parts = 1;
  size_t n = 0;
  size_t begin(int k) const { return n * size_t(k) / size_t(parts); }
  size_t end(int k) const { return begin(k + 1); }
};

// As many parts as there are threads, but none smaller than `grain` (below that, handing work
// to another thread costs more than it saves); one part when `serial` (a traced stage).
Split split(size_t n, size_t grain, bool serial = false);

// Calls part(k) for k in [0, parts): part 0 on the calling thread, the others on the worker
// threads, which are started once and then wait for work (starting a thread for every split
// costs more than many a split saves). Returns when all are done; `part` must not throw. Called
// from a worker, or while another thread's parts run, it runs the parts one after another.
void run_on_workers(int parts, const std::function<void(int)>& part);

// Calls f(k, begin(k), end(k)) for every part, part 0 on the calling thread; returns when all
// are done, rethrowing the first part's exception.
template <class F>
void run_parts(const Split& s, F&& f) {
  if (s.parts <= 1) return f(0, size_t(0), s.n);
  std::vector<std::exception_ptr> failed(s.parts);
  run_on_workers(s.parts, [&](int k) {
    try {
      f(k, s.begin(k), s.end(k));
    } catch (...) {
      failed[k] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

// f(begin, end) over [0, n), split as above.
template <class F>
void parallel_for(size_t n, size_t grain, bool serial, F&& f) {
  run_parts(split(n, grain, serial), [&](int, size_t b, size_t e) { f(b, e); });
}

// Calls f(i) for every i in [0, n), each on whichever thread is free (for a few tasks of unequal
// size, such as pictures); f(i) must write only what belongs to task i.
template <class F>
void for_each_task(size_t n, bool serial, F&& f) {
  std::atomic<size_t> next{0};
  const int parts = split(n, 1, serial).parts;
  run_parts(Split{parts, size_t(parts)}, [&](int, size_t, size_t) {
    for (size_t i; (i = next++) < n;) f(i);
  });
}

}  // namespace pt
