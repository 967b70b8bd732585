// Splits [0, n) into contiguous chunks, one per thread, and runs fn(begin, end) on each.
#pragma once

#include <algorithm>
#include <cstddef>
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

}  // namespace texmesh
