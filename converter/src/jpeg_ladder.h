// Encodes every tile of a texture at every quality of the ladder, in parallel across cores, writing each
// result to disk as soon as it exists: per quality a folder with the shared tables and one abbreviated
// JPEG per tile, and (optionally) a pack file with the same tiles back to back in tile order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "texmesh/image_io.h"
#include "texmesh/progress.h"
#include "tile_grid.h"

namespace texmesh {

struct LadderJob {
  const Pixels* pixels = nullptr;  // 8-bit, 1 or 3 channels
  TileGrid grid;
  std::vector<int> qualities;      // ascending
  std::vector<std::uint8_t> used;  // per tile; unused tiles are encoded flat, in their mean colour
  std::filesystem::path folder;    // the bundle: the templates below are relative to it
  std::string tileUri, tablesUri, packUri;  // the TiledTexture's URI templates ({q}, {x}, {y})
  bool separateFiles = true;
  bool packs = true;
  int threads = 0;
};

// Returns sizes[quality index * tiles + tile]: bytes of each abbreviated tile stream.
std::vector<std::uint32_t> encode_ladder(const LadderJob& job, Progress& progress);

}  // namespace texmesh
