// The binary tables of a tiled texture (spec/README.md, "Binary tables"): little-endian, tiles in
// row-major order (index = y * columns + x, y = 0 the top row of the image).
//   sizes         uint32[qualities][tiles]  bytes of each tile at each ladder quality, as transferred
//   usedTiles     uint8[tiles]              1 when some triangle's texture coordinates reach the tile
//   featureCounts uint32[tiles]             per scale: f_i(x, y)
//   totalSizes    uint64[count]             per scale: D_i(Gamma) over the used tiles
//   qualities     uint8[count][tiles]       per scale: ladder index of each tile's quality at each Gamma
// and, when the texture has rateDistortion:
//   distortions          float32[qualities][tiles]  weighted squared error of each tile at each quality
//   fallbackDistortions  float32[tiles]             the same for the fallback image scaled up
//   lambda.values        float64[count]             the slopes of the grid, ascending
//   lambda.totalSizes    uint64[count]              bytes of the used tiles at each lambda
//   lambda.qualities     uint8[count][tiles]        ladder index of each tile at each lambda
// and, when the texture has progressive tiles:
//   tileStrips           uint8[tiles]               each used tile's strip, 255 for unused ones
//   scanSizes            uint32[tiles][scans]       bytes of each tile's data in each scan
//   steps                uint16[stepCount][2]       the stream's steps: tile, its scan count after the step
//   stepDistortions      float32[stepCount]         the tile's weighted squared error after each step
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "texmesh/extension.h"

namespace texmesh {

struct ScaleTables {
  std::vector<std::uint32_t> featureCounts;  // [tiles]
  std::vector<std::uint64_t> totalSizes;     // [gamma]
  std::vector<std::uint8_t> qualities;       // [gamma][tiles]
};

struct RateDistortionTables {
  std::vector<float> distortions;          // [quality][tiles]
  std::vector<float> fallbackDistortions;  // [tiles]
  std::vector<double> lambdas;             // [lambda]
  std::vector<std::uint64_t> totalSizes;   // [lambda]
  std::vector<std::uint8_t> qualities;     // [lambda][tiles]
};

struct ProgressiveTables {
  std::vector<std::uint8_t> tileStrips;       // [tiles]
  std::vector<std::uint32_t> scanSizes;       // [tiles][scans]
  std::vector<std::uint16_t> steps;           // [step][2]: tile, scans after it
  std::vector<float> stepDistortions;         // [step]
};

struct TileTables {
  std::vector<std::uint32_t> sizes;  // [quality][tiles]
  std::vector<std::uint8_t> used;    // [tiles]
  std::vector<ScaleTables> scales;   // one per level
  std::optional<RateDistortionTables> rd;  // when the texture has rateDistortion
  std::optional<ProgressiveTables> progressive;  // when read (read_progressive_tables)

  std::uint32_t size(std::size_t quality_index, std::size_t tile, std::size_t tiles) const { return sizes[quality_index * tiles + tile]; }
};

// Little-endian bytes of each table, for writing into a buffer view: 2 bytes per uint16, 4 per uint32 or float, 8 per
// uint64 or double, in order, no padding.
std::vector<std::uint8_t> table_bytes(const std::vector<std::uint16_t>& values);
std::vector<std::uint8_t> table_bytes(const std::vector<std::uint32_t>& values);
std::vector<std::uint8_t> table_bytes(const std::vector<std::uint64_t>& values);
std::vector<std::uint8_t> table_bytes(const std::vector<float>& values);
std::vector<std::uint8_t> table_bytes(const std::vector<double>& values);

// Reads every table of `texture`, checks their sizes and that every value a reader uses as an index or a
// cost is usable: Gamma choices within the ladder, rate-distortion choices within the ladder or
// kKeepFallback, distortions finite and >= 0, slopes finite (throws UserError "<json pointer>: reason").
// The progressive tiles' tables are not read: a client fetches only the tables its policy uses.
// Tables a server or a disk garbled are refused here, before any client indexes with them.
TileTables read_tile_tables(const tinygltf::Model& model, const TiledTexture& texture, std::size_t texture_index);

// The same tables with only their sizes checked, for validate, which judges each value by its own rules
// (rule 10) and must see the values as stored. Nothing else should index with these.
TileTables read_tile_tables_as_stored(const tinygltf::Model& model, const TiledTexture& texture, std::size_t texture_index);

// The progressive tiles' tables of `texture` (which must have them), their sizes checked, and with
// `check_values` every value a reader indexes with: steps' tiles and scan counts, used tiles' strips,
// the distortions finite and >= 0 (throws UserError). `used`: the texture's usedTiles.
ProgressiveTables read_progressive_tables(const tinygltf::Model& model, const TiledTexture& texture, std::size_t texture_index,
                                          const std::vector<std::uint8_t>& used, bool check_values = true);

}  // namespace texmesh
