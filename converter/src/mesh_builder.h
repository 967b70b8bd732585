// From parsed OBJ statements to one indexed triangle mesh: triangulates polygons, splits vertices where
// UVs or normals differ (seams), computes smooth normals per smoothing group when the file has none.
#pragma once

#include <string>
#include <vector>

#include "obj_parser.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

struct MeshBuildOptions {
  bool keepTexcoords = true;  // false when no material is textured: UVs would be dead weight
};

struct MeshBuildStats {
  std::size_t polygonsTriangulated = 0;  // faces with more than 3 corners
  std::size_t polygonsWithRepeatedCorners = 0;  // cut to their distinct corners before triangulation
  std::size_t degenerateTrianglesDropped = 0;
  std::size_t normalsComputed = 0;  // vertices whose normal was computed, not read
};

// `materialOf[m]` maps each OBJ material (ObjData::materialNames index) to an output material index.
// Primitives come out in output-material order, triangles in file order within each.
TriangleMesh build_triangle_mesh(const ObjData& obj, const std::vector<std::uint32_t>& materialOf,
                                 const MeshBuildOptions& options, Progress& progress, MeshBuildStats& stats);

}  // namespace texmesh
