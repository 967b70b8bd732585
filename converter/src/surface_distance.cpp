#include "surface_distance.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "morton_code.h"
#include "parallel.h"
#include "radix_sort.h"

namespace texmesh {
namespace {

// `count` points spread over the triangles by area, from a fixed seed.
std::vector<double> area_samples(const std::vector<float>& pos, const std::vector<std::uint32_t>& tris, std::size_t count, std::uint64_t seed) {
  std::vector<double> pts;
  const std::size_t nt = tris.size() / 3;
  if (nt == 0 || count == 0) return pts;
  std::vector<double> cumulative(nt);
  double total = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const float* a = &pos[3 * std::size_t(tris[3 * t])];
    const float* b = &pos[3 * std::size_t(tris[3 * t + 1])];
    const float* c = &pos[3 * std::size_t(tris[3 * t + 2])];
    const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
    const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
    const double x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2], z = e1[0] * e2[1] - e1[1] * e2[0];
    total += std::sqrt(x * x + y * y + z * z);
    cumulative[t] = total;
  }
  if (total <= 0) return pts;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Draw {
    double pick, r1, r2;
  };
  std::vector<Draw> draws(count);
  for (Draw& d : draws) {
    d.pick = unit(rng) * total;
    d.r1 = unit(rng), d.r2 = unit(rng);
  }
  // Each pick's triangle, the first whose cumulative area reaches it: the picks in ascending order
  // (a non-negative double's bits sort as its value) swept once along the triangles, where a binary
  // search for each was most of the sampling.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> ascending(count);
  for (std::size_t i = 0; i < count; ++i) ascending[i] = {std::bit_cast<std::uint64_t>(draws[i].pick), static_cast<std::uint32_t>(i)};
  radix_sort(ascending, 64, [](const std::pair<std::uint64_t, std::uint32_t>& k) { return k.first; });
  std::vector<std::uint32_t> triangle_of(count);
  std::size_t t = 0;
  for (const auto& [bits, i] : ascending) {
    while (t < nt && cumulative[t] < draws[i].pick) ++t;
    triangle_of[i] = static_cast<std::uint32_t>(std::min(nt - 1, t));
  }
  pts.reserve(3 * count);
  for (std::size_t i = 0; i < count; ++i) {
    double r1 = draws[i].r1, r2 = draws[i].r2;
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const std::size_t tri = triangle_of[i];
    const float* a = &pos[3 * std::size_t(tris[3 * tri])];
    const float* b = &pos[3 * std::size_t(tris[3 * tri + 1])];
    const float* c = &pos[3 * std::size_t(tris[3 * tri + 2])];
    for (int d = 0; d < 3; ++d) pts.push_back(a[d] + r1 * (double(b[d]) - a[d]) + r2 * (double(c[d]) - a[d]));
  }
  return pts;
}

std::vector<std::uint8_t> used_vertices(std::size_t vertex_count, const std::vector<std::uint32_t>& tris) {
  std::vector<std::uint8_t> is_used(vertex_count, 0);
  for (std::uint32_t v : tris) is_used[v] = 1;
  return is_used;
}

// The vertices the triangles use, or `count` of them chosen evenly at random when there are more.
std::vector<std::uint32_t> vertex_samples(std::size_t vertex_count, const std::vector<std::uint32_t>& tris, std::size_t count) {
  const std::vector<std::uint8_t> is_used = used_vertices(vertex_count, tris);
  std::vector<std::uint32_t> used;  // ascending
  for (std::size_t v = 0; v < is_used.size(); ++v)
    if (is_used[v]) used.push_back(static_cast<std::uint32_t>(v));
  if (used.size() > count) {
    std::mt19937_64 rng(0x51ED2705u);
    std::shuffle(used.begin(), used.end(), rng);
    used.resize(count);
  }
  return used;
}

struct Partial {
  double max = 0, sum2 = 0;
  std::size_t n = 0;
};

// The points' indices in Morton order: consecutive points are near each other, so each query starts
// from its predecessor's nearest triangle (TriangleBvh::distance) and walks memory the tree keeps close.
std::vector<std::uint32_t> spatial_order(const std::vector<double>& pts) {
  const std::size_t n = pts.size() / 3;
  const MortonGrid grid(pts);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) keyed[i] = {grid.code(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]), static_cast<std::uint32_t>(i)};
  radix_sort(keyed, MortonGrid::kBits, [](const std::pair<std::uint64_t, std::uint32_t>& k) { return k.first; });  // ties in index order
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  return order;
}

// Each point's distance, queried in `order` over the ranges `split` hands out (split(n, fn) calls
// fn(begin, end) on ranges covering [0, n) once); summed in the points' own order, so the figures depend
// neither on the query order nor on the split. A point for which on_surface(i) holds is known to lie on
// the surface (distance 0) and is not searched.
template <typename Split, typename OnSurface>
Partial distances(const std::vector<double>& pts, const std::vector<std::uint32_t>& order, const TriangleBvh& surface, Split&& split,
                  OnSurface&& on_surface) {
  const std::size_t n = pts.size() / 3;
  std::vector<double> d(n);
  split(n, [&](std::size_t b, std::size_t e) {
    std::uint32_t nearest = TriangleBvh::kNoTriangle;
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t i = order[k];
      d[i] = on_surface(i) ? 0.0 : surface.distance(&pts[3 * i], nearest);
    }
  });
  Partial p;
  p.n = n;
  for (double x : d) p.max = std::max(p.max, x), p.sum2 += x * x;
  return p;
}

}  // namespace

SurfaceErrorMeter::SurfaceErrorMeter(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles,
                                     std::size_t samples, int threads)
    : original_(positions, triangles), vertex_count_(positions.size() / 3), samples_(samples), threads_(hardware_threads(threads)) {
  samples_on_original_ = area_samples(positions, triangles, samples, 0x7E3A5CA1u);
  area_sample_count_ = samples_on_original_.size() / 3;
  sampled_vertices_ = vertex_samples(vertex_count_, triangles, samples);
  for (std::uint32_t v : sampled_vertices_)
    samples_on_original_.insert(samples_on_original_.end(), {positions[3 * std::size_t(v)], positions[3 * std::size_t(v) + 1], positions[3 * std::size_t(v) + 2]});
  original_order_ = spatial_order(samples_on_original_);
}

template <typename Split>
SurfaceError SurfaceErrorMeter::measure_split(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, bool shares_vertices,
                                              Split&& split) const {
  const TriangleBvh other(positions, triangles);
  // A sampled vertex of the original that the other surface keeps is one of its corners.
  const std::vector<std::uint8_t> kept = shares_vertices ? used_vertices(vertex_count_, triangles) : std::vector<std::uint8_t>{};
  const Partial to_other = distances(samples_on_original_, original_order_, other, split, [&](std::size_t i) {
    return shares_vertices && i >= area_sample_count_ && kept[sampled_vertices_[i - area_sample_count_]];
  });
  const std::vector<double> on_other = area_samples(positions, triangles, samples_, 0x3C6EF372u);
  const Partial to_original = distances(on_other, spatial_order(on_other), original_, split, [](std::size_t) { return false; });
  SurfaceError e;
  e.max = std::max(to_other.max, to_original.max);
  const std::size_t n = to_other.n + to_original.n;
  e.rms = n ? std::sqrt((to_other.sum2 + to_original.sum2) / double(n)) : 0;
  return e;
}

SurfaceError SurfaceErrorMeter::measure(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, int threads) const {
  const int t = threads > 0 ? threads : threads_;
  return measure_split(positions, triangles, false, [t](std::size_t n, const auto& fn) { parallel_for(n, t, fn); });
}

SurfaceError SurfaceErrorMeter::measure_level(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles, WorkCrew& crew) const {
  if (positions.size() / 3 != vertex_count_) throw std::invalid_argument("a level is measured over the original's own vertices");
  // Chunks of a few hundred queries: small enough that a helper joining late still finds some left, large
  // enough that the one unbounded search each starts with (no nearby answer yet) costs nothing.
  return measure_split(positions, triangles, true, [&crew](std::size_t n, const auto& fn) { crew.run(n, 512, fn); });
}

}  // namespace texmesh
