// Splits [0, n) into contiguous chunks, one per thread, and runs fn(begin, end) on each; or runs a few
// jobs side by side.
#pragma once

#include <algorithm>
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
