// The geometric surface under a TriangleMesh: vertices that share a position are one surface vertex
// (seam copies, and duplicate positions in the file), with one-ring adjacency, boundary and
// non-manifold flags. The scale-space analysis and the decimation both work on it.
#pragma once

#include <cstdint>
#include <vector>

#include "texmesh/scan.h"

namespace texmesh {

struct SurfaceTopology {
  std::vector<std::uint32_t> surfaceOf;  // per mesh vertex: its surface vertex
  std::vector<float> positions;          // xyz per surface vertex
  std::vector<std::uint32_t> triangles;  // surface-vertex triangles, all primitives, degenerate ones left out
  std::vector<std::uint32_t> meshTriangle;  // per surface triangle: its index in the mesh's triangle order

  // One-ring neighbours in compressed rows: neighbours of v are neighbors[offsets[v] .. offsets[v + 1]).
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint32_t> neighbors;

  std::vector<std::uint8_t> boundary;     // 1 when an incident edge has exactly one triangle
  std::vector<std::uint8_t> nonManifold;  // 1 when an incident edge has three or more triangles
  std::vector<float> normals;             // area-weighted unit normal per surface vertex

  double meanEdgeLength = 0;
  double diagonal = 0;  // of the bounding box

  std::size_t vertexCount() const { return positions.size() / 3; }
};

// Mesh triangles are taken primitive by primitive, in order (the numbering meshTriangle refers to).
SurfaceTopology build_surface_topology(const TriangleMesh& mesh, int threads = 0);  // threads 0: all cores

// The surface's vertices in the order the mesh first uses them: entry i is the surface vertex that
// comes i-th. The surface numbers its vertices by position (the weld sorts them by x, then y, then z), so
// a one-ring spans a slab of the model, hundreds of entries apart in every per-vertex array; the mesh's
// order follows its triangles, and a one-ring's entries share cache lines.
std::vector<std::uint32_t> first_use_order(const SurfaceTopology& s);

}  // namespace texmesh
