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
#include "weighted_error.h"
#include "worker_limit.h"

namespace texmesh {

struct LadderJob {
  const Pixels* pixels = nullptr;  // 8-bit, 1 or 3 channels
  TileGrid grid;
  std::vector<int> qualities;      // ascending
  std::vector<std::uint8_t> used;  // per tile; unused tiles are encoded flat, in their mean colour
  std::filesystem::path folder;    // the bundle: the templates below are relative to it
  std::string tileUri, tablesUri, packUri;  // the TiledTexture's URI templates ({q}, {x}, {y})
  const std::vector<float>* weights = nullptr;  // per texel (texel_weights); null: no distortions measured
  bool separateFiles = true;
  bool packs = true;
  int threads = 0;
  WorkerLimit* limit = nullptr;  // when set, a worker encodes a row of tiles only while it holds a turn
};

struct LadderResult {
  std::vector<std::uint32_t> sizes;  // [quality index * tiles + tile]: bytes of each abbreviated tile stream
  // [quality index * tiles + tile]: the weighted squared error of the decoded tile against the source,
  // summed over its texels (mean over channels); 0 for unused tiles, empty without weights.
  std::vector<double> distortions;
  // [quality index * tiles + tile]: stream_fingerprint of the stream those distortions were measured on
  // (the tile spliced with its tables, decoded whole); 0 where none was.
  std::vector<std::uint64_t> decodedStreams;
};

LadderResult encode_ladder(const LadderJob& job, Progress& progress);

// Tiles `now_used` were encoded by encode_ladder as unused (flat) and are used after all (job.used says
// so now): each encoded from the texture at every quality, its distortions measured, its files and its
// bytes in every pack replaced, `result` updated; every other tile stays as it is.
void encode_more_tiles(const LadderJob& job, const std::vector<std::size_t>& now_used, LadderResult& result, Progress& progress);

}  // namespace texmesh
