// KHR_draco_mesh_compression for the core primitives: smaller downloads for loaders that have a Draco
// decoder (three.js DRACOLoader, Babylon, Cesium). Lossy: positions, normals and texture coordinates
// are quantised, and Draco may reorder vertices, so the level data never uses it (see spec/README.md).
#pragma once

#include <tiny_gltf.h>

#include "texmesh/scan.h"

namespace texmesh {

struct DracoOptions {
  int positionBits = 14;
  int normalBits = 10;
  int texcoordBits = 12;
};

// Adds one Draco-compressed primitive per primitive of `mesh` to `out_mesh`, its data in `buffer`;
// marks the extension used and required.
void add_draco_primitives(tinygltf::Model& model, int buffer, const TriangleMesh& mesh, tinygltf::Mesh& out_mesh,
                          const DracoOptions& options = {});

}  // namespace texmesh
