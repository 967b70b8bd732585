// Reading a textured scan in any of the formats convert takes, chosen by the file's extension.
#pragma once

#include <cstdint>
#include <filesystem>

#include "texmesh/image_io.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

struct ScanReadOptions {
  bool allowMissingTexture = false;  // a missing material library or texture falls back to a flat material
  bool allowOutsidePaths = false;    // let the scan's references (mtllib, map_Kd, glTF uris) point outside its folder
  std::uint64_t maxFileBytes = 1ull << 32;
  ImageLimits imageLimits;
};

// .obj (read_obj), .gltf or .glb (read_gltf), .ply (read_ply); anything else is an InputError naming the formats taken.
// `scratch` receives images a file embeds (see read_gltf); the caller removes it.
Scan read_scan(const std::filesystem::path& path, const ScanReadOptions& options, Progress& progress, const std::filesystem::path& scratch);

}  // namespace texmesh
