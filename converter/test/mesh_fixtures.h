// Small generated meshes for the geometry tests: height-field grids, cylinders with a UV seam.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "texmesh/scan.h"

namespace texmesh::test {

// An (n+1) x (n+1) vertex grid over [0,1]^2 with z = height(x, y), UVs = (x, y), one chart, upward normals.
inline TriangleMesh height_grid(int n, const std::function<double(double, double)>& height) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      m.positions.insert(m.positions.end(), {float(x), float(y), float(height(x, y))});
      m.normals.insert(m.normals.end(), {0.0f, 0.0f, 1.0f});
      m.texcoords.insert(m.texcoords.end(), {float(x), float(y)});
    }
  Primitive p;
  auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      p.indices.insert(p.indices.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      p.indices.insert(p.indices.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  m.primitives.push_back(std::move(p));
  return m;
}

// An open cylinder around y: na columns, ny rows, radius(angle, y); u = angle / 2 pi with the seam at
// angle 0 (that column exists twice, at u = 0 and u = 1), v = y.
inline TriangleMesh seamed_cylinder(int na, int ny, const std::function<double(double, double)>& radius) {
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= na; ++i) {
      const double a = 2 * M_PI * (i % na) / na, y = double(j) / ny, r = radius(a, y);
      m.positions.insert(m.positions.end(), {float(r * std::cos(a)), float(y), float(r * std::sin(a))});
      m.normals.insert(m.normals.end(), {float(std::cos(a)), 0.0f, float(std::sin(a))});
      m.texcoords.insert(m.texcoords.end(), {float(double(i) / na), float(y)});
    }
  Primitive p;
  auto id = [&](int i, int j) { return std::uint32_t(j * (na + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < na; ++i) {
      p.indices.insert(p.indices.end(), {id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      p.indices.insert(p.indices.end(), {id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  m.primitives.push_back(std::move(p));
  return m;
}

// A bare triangle surface, as the distance measurements take one.
struct Surface {
  std::vector<float> positions;
  std::vector<std::uint32_t> triangles;
};

// A wavy grid of n x n quads over [0, n]^2, with degenerate triangles mixed in (a repeated corner,
// three collinear corners), as scans and other simplifiers' outputs have them. Every degenerate
// triangle lies on the edges of proper ones.
inline Surface wavy_grid_with_degenerates(int n) {
  Surface s;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) s.positions.insert(s.positions.end(), {float(x), float(y), float(0.3 * std::sin(x * 0.7) * std::cos(y * 0.5))});
  auto at = [&](int x, int y) { return std::uint32_t(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      s.triangles.insert(s.triangles.end(), {at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y), at(x + 1, y + 1), at(x, y + 1)});
      if ((x + y) % 3 == 0) s.triangles.insert(s.triangles.end(), {at(x, y), at(x, y), at(x + 1, y)});
      if (x + 2 <= n && (x + y) % 4 == 1) s.triangles.insert(s.triangles.end(), {at(x, y), at(x + 1, y), at(x + 2, y)});
    }
  return s;
}

}  // namespace texmesh::test
