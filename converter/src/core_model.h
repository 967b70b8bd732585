// The core glTF of a bundle: what any standard loader reads (mesh, materials, their textures and maps).
#pragma once

#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "texmesh/scan.h"

namespace texmesh {

// An image file of the bundle, or its bytes when it goes inside a GLB.
struct ExportedImage {
  std::string fileName;  // inside the bundle folder
  std::string mimeType;  // image/png or image/jpeg
  std::vector<std::uint8_t> embedded;  // the file's bytes when it goes inside a GLB instead of beside it
};

struct CoreModelOptions {
  std::string binUri;       // the core buffer's file; empty for GLB (binary chunk)
  bool doubleSided = true;  // scans are open surfaces more often than not
  std::string generator;
  bool draco = false;  // compress the core primitives with KHR_draco_mesh_compression (lossy, required)
};

// The core shows `mesh` (the fallback level) with the scan's materials; `images[i]` is the exported form
// of scan.textures[i], followed by those of scan.mapImages (or none, and the materials show no other
// maps); images with `embedded` bytes go into the core buffer.
tinygltf::Model build_core_model(const Scan& scan, const TriangleMesh& mesh, const std::vector<ExportedImage>& images,
                                 const CoreModelOptions& options);

}  // namespace texmesh
