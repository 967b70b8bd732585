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
  std::filesystem::path folder;    // receives q<QQQ>/tables.jpg, q<QQQ>/<x>_<y>.jpg, q<QQQ>.pack
  bool separateFiles = true;
  bool packs = true;
  int threads = 0;
};

// Relative names inside the folder, as the spec's URI templates expand them.
std::string quality_folder(int quality);                 // "q080"
std::string tile_file(int quality, int x, int y);        // "q080/3_7.jpg"
std::string tables_file(int quality);                    // "q080/tables.jpg"
std::string pack_file(int quality);                      // "q080.pack"

// Returns sizes[quality index * tiles + tile]: bytes of each abbreviated tile stream.
std::vector<std::uint32_t> encode_ladder(const LadderJob& job, Progress& progress);

}  // namespace texmesh
