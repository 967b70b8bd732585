#include "surface_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "parallel.h"
#include "radix_sort.h"

namespace texmesh {
namespace {

using Vec = std::array<double, 3>;

// Squared distance from p to triangle (a, b, c): Ericson, Real-Time Collision Detection, 5.1.5.
double point_triangle_distance2(const double* p, const Vec& a, const Vec& b, const Vec& c) {
  auto sub = [](const Vec& x, const Vec& y) { return Vec{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  auto dot = [](const Vec& x, const Vec& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
  const Vec pp{p[0], p[1], p[2]};
  const Vec ab = sub(b, a), ac = sub(c, a), ap = sub(pp, a);
  auto dist2 = [&](const Vec& q) {
    const Vec d = sub(pp, q);
    return dot(d, d);
  };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dist2(a);
  const Vec bp = sub(pp, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dist2(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return dist2({a[0] + v * ab[0], a[1] + v * ab[1], a[2] + v * ab[2]});
  }
  const Vec cp = sub(pp, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dist2(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return dist2({a[0] + w * ac[0], a[1] + w * ac[1], a[2] + w * ac[2]});
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return dist2({b[0] + w * (c[0] - b[0]), b[1] + w * (c[1] - b[1]), b[2] + w * (c[2] - b[2])});
  }
  const double denom = 1 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return dist2({a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w});
}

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
  pts.reserve(3 * count);
  for (std::size_t i = 0; i < count; ++i) {
    const double pick = unit(rng) * total;
    const std::size_t t = std::min<std::size_t>(nt - 1, std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()));
    double r1 = unit(rng), r2 = unit(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const float* a = &pos[3 * std::size_t(tris[3 * t])];
    const float* b = &pos[3 * std::size_t(tris[3 * t + 1])];
    const float* c = &pos[3 * std::size_t(tris[3 * t + 2])];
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

// Spreads the low 21 bits of x to every third bit.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1FFFFF;
  x = (x | x << 32) & 0x1F00000000FFFFull;
  x = (x | x << 16) & 0x1F0000FF0000FFull;
  x = (x | x << 8) & 0x100F00F00F00F00Full;
  x = (x | x << 4) & 0x10C30C30C30C30C3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

// The points' indices in Morton order: consecutive points are near each other, so each query starts
// from its predecessor's nearest triangle (TriangleBvh::distance) and walks memory the tree keeps close.
std::vector<std::uint32_t> spatial_order(const std::vector<double>& pts) {
  const std::size_t n = pts.size() / 3;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], pts[3 * i + std::size_t(d)]), hi[d] = std::max(hi[d], pts[3 * i + std::size_t(d)]);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t code = 0;
    for (int d = 0; d < 3; ++d) {
      const double extent = hi[d] - lo[d];
      const double t = extent > 0 ? (pts[3 * i + std::size_t(d)] - lo[d]) / extent : 0.0;
      const double cell = t >= 0 ? std::min(t, 1.0) * 2097151.0 : 0.0;  // a NaN coordinate sorts first, not undefined
      code |= spread3(static_cast<std::uint64_t>(cell)) << d;
    }
    keyed[i] = {code, static_cast<std::uint32_t>(i)};
  }
  radix_sort(keyed, 63, [](const std::pair<std::uint64_t, std::uint32_t>& k) { return k.first; });  // ties in index order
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

// Top-down median splits on the centroids, which travel with their triangle's index so that each
// node's pass reads them in a row; the boxes then bottom-up, each node's the union of its children's
// (children come after their parent), leaves' from their corners. The hierarchy's shape only prunes the
// search: every distance it answers is the exact minimum over the triangles.
TriangleBvh::TriangleBvh(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles) {
  const std::size_t nt = triangles.size() / 3;
  struct Item {
    float centroid[3];
    std::uint32_t triangle;
  };
  std::vector<Item> items(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    items[t].triangle = std::uint32_t(t);
    for (int d = 0; d < 3; ++d)
      items[t].centroid[d] = (positions[3 * std::size_t(triangles[3 * t]) + std::size_t(d)] + positions[3 * std::size_t(triangles[3 * t + 1]) + std::size_t(d)] +
                              positions[3 * std::size_t(triangles[3 * t + 2]) + std::size_t(d)]) / 3.0f;
  }
  struct Task {
    std::uint32_t node, first, count;
  };
  nodes_.reserve(nt / 2 + 1);
  nodes_.push_back({});
  std::vector<Task> stack{{0, 0, static_cast<std::uint32_t>(nt)}};
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    if (task.count <= 4) {
      nodes_[task.node].first = task.first;
      nodes_[task.node].count = task.count;
      continue;
    }
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (std::uint32_t i = task.first; i < task.first + task.count; ++i)
      for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], items[i].centroid[d]), hi[d] = std::max(hi[d], items[i].centroid[d]);
    int axis = 0;
    for (int d = 1; d < 3; ++d)
      if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
    const std::uint32_t mid = task.first + task.count / 2;
    std::nth_element(items.begin() + task.first, items.begin() + mid, items.begin() + task.first + task.count,
                     [axis](const Item& a, const Item& b) { return a.centroid[axis] < b.centroid[axis]; });
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_[task.node].first = left;
    nodes_[task.node].count = 0;
    nodes_.push_back({});
    nodes_.push_back({});
    stack.push_back({left, task.first, mid - task.first});
    stack.push_back({left + 1, mid, task.first + task.count - mid});
  }
  corners_.resize(9 * nt);
  for (std::size_t i = 0; i < nt; ++i)
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        corners_[9 * i + 3 * std::size_t(k) + std::size_t(d)] = positions[3 * std::size_t(triangles[3 * std::size_t(items[i].triangle) + std::size_t(k)]) + std::size_t(d)];
  for (std::size_t n = nodes_.size(); n-- > 0;) {
    Node& node = nodes_[n];
    for (int d = 0; d < 3; ++d) node.lo[d] = INFINITY, node.hi[d] = -INFINITY;
    if (node.count > 0 || nodes_.size() == 1) {  // a leaf (the root alone is one, perhaps empty)
      for (std::size_t c = 9 * std::size_t(node.first); c < 9 * std::size_t(node.first + node.count); c += 3)
        for (int d = 0; d < 3; ++d) node.lo[d] = std::min(node.lo[d], corners_[c + std::size_t(d)]), node.hi[d] = std::max(node.hi[d], corners_[c + std::size_t(d)]);
      continue;
    }
    for (const Node* child : {&nodes_[node.first], &nodes_[node.first + 1]})
      for (int d = 0; d < 3; ++d) node.lo[d] = std::min(node.lo[d], child->lo[d]), node.hi[d] = std::max(node.hi[d], child->hi[d]);
  }
}

double TriangleBvh::distance(const double p[3], std::uint32_t& nearest) const {
  if (nodes_.empty() || corners_.empty()) return INFINITY;
  auto triangle_distance2 = [&](std::uint32_t i) {
    const float* c = &corners_[9 * std::size_t(i)];
    return point_triangle_distance2(p, {c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]});
  };
  auto box_distance2 = [&](const Node& n) {
    double d2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double x = p[d] < n.lo[d] ? n.lo[d] - p[d] : (p[d] > n.hi[d] ? p[d] - n.hi[d] : 0);
      d2 += x * x;
    }
    return d2;
  };
  double best = INFINITY;
  // A degenerate hint can give NaN (Ericson's formula divides by its zero area), which would bound
  // nothing: the search then starts unbounded, as without a hint.
  if (nearest < corners_.size() / 9) {
    const double d2 = triangle_distance2(nearest);
    best = d2 < INFINITY ? d2 : INFINITY;
  } else {
    nearest = kNoTriangle;
  }
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (box_distance2(n) >= best) continue;
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
        if (const double d2 = triangle_distance2(i); d2 < best) best = d2, nearest = i;
      continue;
    }
    const double dl = box_distance2(nodes_[n.first]), dr = box_distance2(nodes_[n.first + 1]);
    // Visit the nearer child first (pushed last).
    if (dl < dr) {
      if (dr < best) stack[top++] = n.first + 1;
      if (dl < best) stack[top++] = n.first;
    } else {
      if (dl < best) stack[top++] = n.first;
      if (dr < best) stack[top++] = n.first + 1;
    }
  }
  return std::sqrt(best);
}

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
