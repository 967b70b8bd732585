// A texture's tiles as one embedded stream of progressive JPEG scans (issue 11, point 3;
// docs/streaming.md, "Progressive JPEG tiles"): every used tile a progressive JPEG whose Huffman tables
// its strip shares (progressive_strip.h), and an order over all tiles' scans, the most gain per byte
// first from every tile at the fallback, along each tile's lower convex hull of bytes against error. A
// client that reads the stream from its start holds, at any cut, the best texture those bytes can give
// along that order, and never fetches a byte twice.
#pragma once

#include <cstdint>
#include <vector>

#include "progressive_strip.h"
#include "texmesh/extension.h"
#include "texmesh/image_io.h"
#include "texmesh/tile_tables.h"
#include "tile_grid.h"

namespace texmesh {

struct StreamStep {
  std::uint32_t tile = 0;
  std::uint32_t scans = 0;  // the tile's scans once this step has arrived (more than before it)
  std::uint32_t bytes = 0;  // of scan data the step brings
  double distortion = 0;    // the tile's weighted squared error then
};

struct ProgressiveStream {
  std::vector<ProgressiveStrip> strips;
  std::vector<std::uint32_t> stripOf, slotOf;  // per tile: its strip and its place in it (used tiles)
  std::vector<StreamStep> steps;               // in stream order
  // [tile][prefix] bytes of scan data and weighted squared error of the first prefix + 1 scans, decoded.
  std::vector<std::vector<std::uint32_t>> prefixBytes;
  std::vector<std::vector<double>> prefixErrors;

  // Tile `tile`'s first `scans` scans as a JPEG file.
  std::vector<std::uint8_t> tile_prefix(std::uint32_t tile, std::uint32_t scans) const;
};

struct StreamJob {
  const Pixels* pixels = nullptr;  // 8-bit, 1 or 3 channels
  TileGrid grid;
  std::vector<std::uint8_t> used;             // per tile; only used tiles are in the stream
  const std::vector<float>* weights = nullptr;  // per texel (texel_weights)
  std::vector<double> fallbackDistortions;    // per tile: its error before any of its scans
  StripCoding coding;
  int threads = 0;  // 0: one per core
};

ProgressiveStream build_progressive_stream(const StreamJob& job);

// The order alone, from any tiles' prefixes ([tile][prefix] bytes and errors, growing bytes) and their
// errors at the fallback: a step of a tile goes from one point of its lower convex hull of (bytes,
// error), the fallback at 0 bytes first, to the next; all tiles' steps by falling gain per byte. A
// prefix that costs no less or lowers the error no more than the hull point before it is passed over.
std::vector<StreamStep> stream_order(const std::vector<std::vector<std::uint32_t>>& prefix_bytes, const std::vector<std::vector<double>>& prefix_errors,
                                     const std::vector<double>& fallback, const std::vector<std::uint8_t>& used);

// The stream as its file (the strips' frames and scan markers, then every step's data in order), with
// the record and tables that describe it; the record's buffer views are left for the writer.
struct StreamFile {
  std::vector<std::uint8_t> bytes;
  ProgressiveTiles record;
  ProgressiveTables tables;
};
StreamFile stream_file(const ProgressiveStream& stream, const std::string& uri);

}  // namespace texmesh
