#include "surface_topology.h"

#include "parallel.h"
#include "radix_sort.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace texmesh {
namespace {

std::uint32_t float_bits(float f) {
  if (f == 0.0f) f = 0.0f;  // -0 and +0 are the same place
  std::uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// Every triangle side as min << 32 | max of its two ends, ascending: a counting sort by the smaller end
// (one pass to count, one to place), then each vertex's handful of sides by the larger end.
std::vector<std::uint64_t> sorted_sides(const std::vector<std::uint32_t>& triangles, std::size_t vertex_count) {
  std::vector<std::uint32_t> start(vertex_count + 1, 0);
  auto for_each_side = [&](auto&& fn) {
    for (std::size_t i = 0; i < triangles.size(); i += 3)
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t a = triangles[i + k], b = triangles[i + (k + 1) % 3];
        fn(std::min(a, b), std::max(a, b));
      }
  };
  for_each_side([&](std::uint32_t lo, std::uint32_t) { ++start[lo + 1]; });
  for (std::size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<std::uint64_t> sides(triangles.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for_each_side([&](std::uint32_t lo, std::uint32_t hi) { sides[fill[lo]++] = std::uint64_t(lo) << 32 | hi; });
  for (std::size_t v = 0; v < vertex_count; ++v) std::sort(sides.begin() + start[v], sides.begin() + start[v + 1]);
  return sides;
}

// Area-weighted vertex normals on the welded surface, so seam copies agree.
std::vector<float> vertex_normals(const std::vector<float>& positions, const std::vector<std::uint32_t>& triangles) {
  const std::size_t nv = positions.size() / 3;
  std::vector<double> nsum(3 * nv, 0.0);
  for (std::size_t i = 0; i < triangles.size(); i += 3) {
    const float* p0 = &positions[3 * std::size_t(triangles[i])];
    const float* p1 = &positions[3 * std::size_t(triangles[i + 1])];
    const float* p2 = &positions[3 * std::size_t(triangles[i + 2])];
    const double e1[3] = {double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]};
    const double e2[3] = {double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]};
    const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) nsum[3 * std::size_t(triangles[i + std::size_t(k)]) + std::size_t(d)] += c[d];
  }
  std::vector<float> normals(3 * nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const double len = std::sqrt(nsum[3 * v] * nsum[3 * v] + nsum[3 * v + 1] * nsum[3 * v + 1] + nsum[3 * v + 2] * nsum[3 * v + 2]);
    for (int d = 0; d < 3; ++d) normals[3 * v + std::size_t(d)] = len > 0 ? float(nsum[3 * v + std::size_t(d)] / len) : (d == 1 ? 1.0f : 0.0f);
  }
  return normals;
}

}  // namespace

SurfaceTopology build_surface_topology(const TriangleMesh& mesh, int threads_wanted) {
  const int threads = hardware_threads(threads_wanted);
  SurfaceTopology t;
  const std::size_t n = mesh.vertexCount();

  // Weld by exact position: sort vertex ids by their coordinates' bits, x first.
  struct Keyed {
    std::uint32_t x, y, z, id;
  };
  std::vector<Keyed> keyed(n);
  for (std::size_t v = 0; v < n; ++v)
    keyed[v] = {float_bits(mesh.positions[3 * v]), float_bits(mesh.positions[3 * v + 1]), float_bits(mesh.positions[3 * v + 2]),
                static_cast<std::uint32_t>(v)};
  radix_sort(keyed, 32, [](const Keyed& k) { return k.z; });
  radix_sort(keyed, 32, [](const Keyed& k) { return k.y; });
  radix_sort(keyed, 32, [](const Keyed& k) { return k.x; });
  t.surfaceOf.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Keyed& k = keyed[i];
    if (i == 0 || k.x != keyed[i - 1].x || k.y != keyed[i - 1].y || k.z != keyed[i - 1].z)
      for (std::size_t d = 0; d < 3; ++d) t.positions.push_back(mesh.positions[3 * std::size_t(k.id) + d]);
    t.surfaceOf[k.id] = static_cast<std::uint32_t>(t.positions.size() / 3 - 1);
  }
  const std::size_t nv = t.vertexCount();

  std::uint32_t mesh_tri = 0;
  t.triangles.reserve(3 * mesh.triangleCount());
  t.meshTriangle.reserve(mesh.triangleCount());
  for (const Primitive& p : mesh.primitives)
    for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3, ++mesh_tri) {
      const std::uint32_t a = t.surfaceOf[p.indices[i]], b = t.surfaceOf[p.indices[i + 1]], c = t.surfaceOf[p.indices[i + 2]];
      if (a == b || b == c || a == c) continue;  // two corners at one place: no area, no topology
      t.triangles.insert(t.triangles.end(), {a, b, c});
      t.meshTriangle.push_back(mesh_tri);
    }

  // Edges and normals need only the triangles: the normals are made beside the edges.
  auto make_edges = [&] {
    // Edges with their triangle counts, from the sorted triangle sides.
    const std::vector<std::uint64_t> edges = sorted_sides(t.triangles, nv);
    t.boundary.assign(nv, 0);
    t.nonManifold.assign(nv, 0);
    std::vector<std::uint32_t> degree(nv, 0);
    double edge_sum = 0;
    std::size_t edge_count = 0;
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      const auto a = static_cast<std::uint32_t>(edges[i] >> 32), b = static_cast<std::uint32_t>(edges[i] & 0xFFFFFFFFu);
      const std::size_t uses = j - i;
      if (uses == 1) t.boundary[a] = t.boundary[b] = 1;
      if (uses >= 3) t.nonManifold[a] = t.nonManifold[b] = 1;
      ++degree[a];
      ++degree[b];
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const double d = double(t.positions[3 * a + std::size_t(k)]) - t.positions[3 * b + std::size_t(k)];
        d2 += d * d;
      }
      edge_sum += std::sqrt(d2);
      ++edge_count;
      i = j;
    }
    t.meanEdgeLength = edge_count ? edge_sum / double(edge_count) : 0;

    t.offsets.assign(nv + 1, 0);
    for (std::size_t v = 0; v < nv; ++v) t.offsets[v + 1] = t.offsets[v] + degree[v];
    t.neighbors.resize(t.offsets[nv]);
    std::vector<std::uint32_t> fill(t.offsets.begin(), t.offsets.end() - 1);
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      const auto a = static_cast<std::uint32_t>(edges[i] >> 32), b = static_cast<std::uint32_t>(edges[i] & 0xFFFFFFFFu);
      t.neighbors[fill[a]++] = b;
      t.neighbors[fill[b]++] = a;
      i = j;
    }
  };
  auto make_normals = [&] { t.normals = vertex_normals(t.positions, t.triangles); };
  if (threads > 1) {
    run_side_by_side(2, [&](std::size_t job) { job == 0 ? make_edges() : make_normals(); });
  } else {
    make_edges();
    make_normals();
  }

  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t v = 0; v < nv; ++v)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], t.positions[3 * v + std::size_t(d)]);
      hi[d] = std::max(hi[d], t.positions[3 * v + std::size_t(d)]);
    }
  double diag2 = 0;
  for (int d = 0; d < 3; ++d) diag2 += nv ? (double(hi[d]) - lo[d]) * (double(hi[d]) - lo[d]) : 0;
  t.diagonal = std::sqrt(diag2);
  return t;
}

std::vector<std::uint32_t> first_use_order(const SurfaceTopology& s) {
  const std::size_t nv = s.vertexCount();
  std::vector<std::uint8_t> placed(nv, 0);
  std::vector<std::uint32_t> order;
  order.reserve(nv);
  for (std::uint32_t sv : s.surfaceOf)
    if (!placed[sv]) placed[sv] = 1, order.push_back(sv);
  for (std::uint32_t sv = 0; sv < nv; ++sv)  // every surface vertex comes from a mesh vertex; a permutation regardless
    if (!placed[sv]) order.push_back(sv);
  return order;
}

}  // namespace texmesh
