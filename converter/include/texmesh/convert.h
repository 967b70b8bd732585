// The converter pipeline: a scan (OBJ, glTF, GLB or PLY) in, a glTF bundle folder out, assembled aside and moved into place
// only once complete and checked.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "texmesh/lod.h"
#include "texmesh/scan_reader.h"
#include "texmesh/tile_options.h"
#include "texmesh/progress.h"

namespace texmesh {

struct ConvertOptions {
  std::filesystem::path input;      // the .obj, .gltf, .glb or .ply file
  std::filesystem::path outputDir;  // the bundle folder
  bool glb = false;                 // one .glb for the core instead of .gltf + .bin + images
  bool force = false;               // replace a non-empty output folder
  bool doubleSided = true;
  ScanReadOptions read;
  LodOptions lod;
  int fallbackLevel = 0;  // the level the core glTF shows, counted from the coarsest
  bool draco = false;     // core primitives with KHR_draco_mesh_compression (lossy; loaders need a Draco decoder)
  bool meshopt = false;   // level data also as EXT_meshopt_compression (order-preserving; fallback kept)
  TileOptions tiles;
};

struct BundleFile {
  std::string name;  // relative to the bundle folder
  std::uint64_t bytes = 0;
};

struct ConvertResult {
  std::filesystem::path coreFile;  // the .gltf or .glb inside the bundle folder
  std::vector<BundleFile> files;
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  std::size_t materials = 0;
  std::size_t textures = 0;
  std::size_t levels = 0;
  std::size_t coreTriangles = 0;  // the fallback level's
};

ConvertResult convert(const ConvertOptions& options, Progress& progress);

}  // namespace texmesh
