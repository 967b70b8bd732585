#include "triangulate.h"

#include <array>
#include <cmath>

namespace texmesh {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 position(const std::vector<float>& p, std::uint32_t i) {
  return {p[3 * std::size_t(i)], p[3 * std::size_t(i) + 1], p[3 * std::size_t(i) + 2]};
}

// The corner ring with consecutive repeats removed, and a polygon written k times over cut to one turn.
std::vector<std::uint32_t> clean_ring(std::span<const std::uint32_t> polygon) {
  std::vector<std::uint32_t> ring;  // offsets into polygon
  ring.reserve(polygon.size());
  for (std::uint32_t i = 0; i < polygon.size(); ++i)
    if (ring.empty() || polygon[ring.back()] != polygon[i]) ring.push_back(i);
  while (ring.size() > 1 && polygon[ring.back()] == polygon[ring.front()]) ring.pop_back();
  // A polygon written several times over (possibly ending part-way through a turn) is one turn.
  const std::size_t n = ring.size();
  for (std::size_t period = 3; period * 2 <= n; ++period) {
    bool repeats = true;
    for (std::size_t i = period; i < n && repeats; ++i) repeats = polygon[ring[i]] == polygon[ring[i % period]];
    if (repeats) {
      ring.resize(period);
      break;
    }
  }
  return ring;
}

}  // namespace

std::size_t triangulate_polygon(std::span<const std::uint32_t> polygon, const std::vector<float>& positions,
                                std::vector<std::uint32_t>& triangles) {
  std::vector<std::uint32_t> ring = clean_ring(polygon);
  const std::size_t n = ring.size();
  if (n < 3) return 0;
  if (n == 3) {
    triangles.insert(triangles.end(), ring.begin(), ring.end());
    return 1;
  }

  // Newell's normal picks the projection plane and the winding.
  Vec3 normal{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = position(positions, polygon[ring[i]]);
    const Vec3 b = position(positions, polygon[ring[(i + 1) % n]]);
    normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
    normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
    normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  std::size_t axis = 0;
  for (std::size_t k = 1; k < 3; ++k)
    if (std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
  const std::size_t u_axis = (axis + 1) % 3, v_axis = (axis + 2) % 3;
  const double flip = normal[axis] < 0 ? -1.0 : 1.0;  // make the projected polygon counter-clockwise

  std::vector<double> u(n), v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = position(positions, polygon[ring[i]]);
    u[i] = p[u_axis];
    v[i] = p[v_axis] * flip;
  }
  auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (u[b] - u[a]) * (v[c] - v[a]) - (v[b] - v[a]) * (u[c] - u[a]);
  };

  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto same_place = [&](std::size_t p, std::size_t q) { return u[p] == u[q] && v[p] == v[q]; };
  auto is_ear = [&](std::size_t b) {
    const std::size_t a = prev[b], c = next[b];
    if (cross(a, b, c) <= 0) return false;  // reflex or degenerate corner
    for (std::size_t p = next[c]; p != a; p = next[p]) {
      // A corner at the same place as a, b or c (a keyholed polygon visits a vertex twice) does not block;
      // any other corner inside the ear or on its edges does.
      if (same_place(p, a) || same_place(p, b) || same_place(p, c)) continue;
      if (cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0) return false;
    }
    return true;
  };

  std::size_t remaining = n, cursor = 0, misses = 0, emitted = 0;
  while (remaining > 3) {
    if (is_ear(cursor) || misses >= remaining) {
      // After a full turn without an ear (a self-intersecting or numerically flat polygon) the cursor
      // corner is clipped anyway, so the loop always ends with n - 2 triangles.
      triangles.insert(triangles.end(), {ring[prev[cursor]], ring[cursor], ring[next[cursor]]});
      ++emitted;
      next[prev[cursor]] = next[cursor];
      prev[next[cursor]] = prev[cursor];
      cursor = prev[cursor];
      --remaining;
      misses = 0;
    } else {
      cursor = next[cursor];
      ++misses;
    }
  }
  triangles.insert(triangles.end(), {ring[prev[cursor]], ring[cursor], ring[next[cursor]]});
  return emitted + 1;
}

}  // namespace texmesh
