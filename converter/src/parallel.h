// Splits [0, n) into contiguous chunks, one per thread, and runs fn(begin, end) on each (once, or pass
// after pass in step); or runs a few jobs side by side.
#pragma once

#include <algorithm>
#include <barrier>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace texmesh {

inline int hardware_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 1;
}

template <typename Fn>
void parallel_for(std::size_t n, int threads, Fn&& fn) {
  const std::size_t t = std::min<std::size_t>(std::max(1, threads), std::max<std::size_t>(1, n / 4096));
  if (t <= 1) {
    fn(std::size_t(0), n);
    return;
  }
  std::vector<std::thread> pool;
  const std::size_t chunk = (n + t - 1) / t;
  for (std::size_t i = 1; i < t; ++i) {
    const std::size_t b = i * chunk, e = std::min(n, b + chunk);
    if (b < e) pool.emplace_back([&fn, b, e] { fn(b, e); });
  }
  fn(std::size_t(0), std::min(n, chunk));
  for (auto& th : pool) th.join();
}

// For a loop of many short passes over [0, n), each reading what the pass before wrote anywhere in the
// range: the same chunks as parallel_for, each on its thread for every pass, which calls sync() after a
// pass to wait there until every chunk has done it. Threads start once, not once a pass (a start costs
// about 50 us, a pass over 100k vertices a few hundred). fn(begin, end, sync) must not throw: a
// thread that left would keep the others waiting at their next sync.
template <typename Fn>
void parallel_passes(std::size_t n, int threads, Fn&& fn) {
  const std::size_t t = std::min<std::size_t>(std::max(1, threads), std::max<std::size_t>(1, n / 4096));
  if (t <= 1) {
    fn(std::size_t(0), n, [] {});
    return;
  }
  const std::size_t chunk = (n + t - 1) / t;
  std::barrier meeting(static_cast<std::ptrdiff_t>(t));
  auto sync = [&meeting] { meeting.arrive_and_wait(); };
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < t; ++i) pool.emplace_back([&fn, &sync, i, chunk, n] { fn(std::min(n, i * chunk), std::min(n, (i + 1) * chunk), sync); });
  fn(std::size_t(0), std::min(n, chunk), sync);
  for (auto& th : pool) th.join();
}

// Runs job(0) .. job(n - 1) at once, job(0) on the calling thread; returns when all have ended, then
// rethrows the first job's exception if any threw (out of memory in a thread is the caller's error, not a
// terminate).
template <typename Job>
void run_side_by_side(std::size_t n, Job&& job) {
  std::vector<std::exception_ptr> failed(n);
  auto guarded = [&](std::size_t i) {
    try {
      job(i);
    } catch (...) {
      failed[i] = std::current_exception();
    }
  };
  std::vector<std::thread> others;
  for (std::size_t i = 1; i < n; ++i) others.emplace_back(guarded, i);
  if (n > 0) guarded(0);
  for (std::thread& t : others) t.join();
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
}

}  // namespace texmesh
