// Comparing two readings of one scan (from different formats or tools) vertex by vertex, within the
// tolerance the exporter's quantization or number printing allows.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "texmesh/scan.h"

namespace texmesh::test {

// Every vertex of `b` has one in `a` within `position_tol` whose UV is within `uv_tol`.
inline ::testing::AssertionResult every_vertex_matches(const Scan& a, const Scan& b, double position_tol, double uv_tol) {
  std::map<std::array<long, 3>, std::vector<std::uint32_t>> cells;
  auto cell = [&](const float* p, int dx, int dy, int dz) {
    return std::array<long, 3>{long(std::floor(p[0] / position_tol)) + dx, long(std::floor(p[1] / position_tol)) + dy, long(std::floor(p[2] / position_tol)) + dz};
  };
  for (std::uint32_t v = 0; v < a.mesh.vertexCount(); ++v) cells[cell(&a.mesh.positions[3 * v], 0, 0, 0)].push_back(v);
  for (std::uint32_t v = 0; v < b.mesh.vertexCount(); ++v) {
    const float* p = &b.mesh.positions[3 * v];
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = cells.find(cell(p, dx, dy, dz));
          if (it == cells.end()) continue;
          for (std::uint32_t w : it->second) {
            const float* q = &a.mesh.positions[3 * w];
            if (std::abs(p[0] - q[0]) > position_tol || std::abs(p[1] - q[1]) > position_tol || std::abs(p[2] - q[2]) > position_tol) continue;
            if (!b.mesh.texcoords.empty() &&
                (std::abs(b.mesh.texcoords[2 * v] - a.mesh.texcoords[2 * w]) > uv_tol || std::abs(b.mesh.texcoords[2 * v + 1] - a.mesh.texcoords[2 * w + 1]) > uv_tol))
              continue;
            found = true;
            break;
          }
        }
    if (!found)
      return ::testing::AssertionFailure() << "vertex " << v << " at (" << p[0] << ", " << p[1] << ", " << p[2] << ") has no counterpart within " << position_tol;
  }
  return ::testing::AssertionSuccess();
}

inline double diagonal(const Scan& s) {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < s.mesh.positions.size(); ++i) lo[i % 3] = std::min(lo[i % 3], s.mesh.positions[i]), hi[i % 3] = std::max(hi[i % 3], s.mesh.positions[i]);
  return std::sqrt(double(hi[0] - lo[0]) * (hi[0] - lo[0]) + double(hi[1] - lo[1]) * (hi[1] - lo[1]) + double(hi[2] - lo[2]) * (hi[2] - lo[2]));
}

inline double uv_range(const Scan& s) {
  double range = 0;
  for (int c = 0; c < 2; ++c) {
    float lo = 1e30f, hi = -1e30f;
    for (std::size_t i = std::size_t(c); i < s.mesh.texcoords.size(); i += 2) lo = std::min(lo, s.mesh.texcoords[i]), hi = std::max(hi, s.mesh.texcoords[i]);
    range = std::max(range, double(hi - lo));
  }
  return range;
}

}  // namespace texmesh::test
