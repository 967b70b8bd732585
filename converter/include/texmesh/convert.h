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

// Throws OptionError naming the first field out of its range ("tiles.quality", "lod.targets"), with the
// range in words; convert() calls it before reading anything, so a bad option costs no work.
void check_convert_options(const ConvertOptions& options);

// Reads the scan, builds the levels and the tiles, writes the bundle beside `outputDir`, checks it against
// every rule of the spec and moves it into place. Throws OptionError, InputError (the scan), UserError
// (the output folder), Cancelled (progress said stop); a runtime_error is a bug (the check failed).
ConvertResult convert(const ConvertOptions& options, Progress& progress);

// The same for a scan already in memory (built by the caller, or read with read_scan): `options.input` is
// ignored but names the scan in messages. The scan is checked as a reader would have (indices in range,
// one normal per vertex, UVs where textures are, textures probed from files; InputError otherwise).
ConvertResult convert_scan(const Scan& scan, const ConvertOptions& options, Progress& progress);

}  // namespace texmesh
