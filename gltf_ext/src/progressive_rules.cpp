// A tiled texture's progressive tiles against rules 10 to 12 (progressive_rules.h).
#include "progressive_rules.h"

#include <cmath>
#include <string>

#include "texmesh/jpeg_codec.h"
#include "texmesh/progressive_tile.h"
#include "texmesh/tile_addressing.h"

namespace texmesh {

void check_progressive(const TiledTexture& tex, const TileTables& tables, std::size_t index, const std::filesystem::path& folder,
                       const ValidationOptions& options, RuleSink& sink) {
  const ProgressiveTiles& p = *tex.progressive;
  const ProgressiveTables& pt = *tables.progressive;
  const std::string at = kExtensionPointer + "/textures/" + std::to_string(index) + "/progressive";
  const std::size_t tiles = tex.tileCount(), scans = p.scans;
  // Rule 11: the shared parts lie in the header, the header in the file.
  if (p.headerLength > p.byteLength) {
    sink.add(11, at + "/headerLength", std::to_string(p.headerLength) + " bytes, more than the file's " + std::to_string(p.byteLength));
    return;
  }
  for (std::size_t s = 0; s < p.strips.size(); ++s) {
    std::vector<std::pair<std::string, ByteRange>> ranges{{"/frame", p.strips[s].frame}};
    for (std::size_t k = 0; k < p.strips[s].scanMarkers.size(); ++k) ranges.push_back({"/scanMarkers/" + std::to_string(k), p.strips[s].scanMarkers[k]});
    for (const auto& [where, r] : ranges)
      if (r.offset > p.headerLength || r.length > p.headerLength - r.offset) {
        sink.add(11, at + "/strips/" + std::to_string(s) + where, "bytes [" + std::to_string(r.offset) + ", +" + std::to_string(r.length) + ") lie outside the header (" +
                                                                     std::to_string(p.headerLength) + " bytes)");
        return;
      }
  }
  // Rule 10: strips and scan sizes per tile, then the steps.
  for (std::size_t t = 0; t < tiles; ++t) {
    const bool used = tables.used[t];
    if (used ? pt.tileStrips[t] >= p.strips.size() : pt.tileStrips[t] != 255) {
      sink.add(10, at + "/tileStrips", "tile " + std::to_string(t) + ": strip " + std::to_string(pt.tileStrips[t]) +
                                           (used ? " does not exist" : ", but an unused tile's must be 255"));
      return;
    }
    for (std::size_t k = 0; k < scans && !used; ++k)
      if (pt.scanSizes[t * scans + k]) {
        sink.add(10, at + "/scanSizes", "tile " + std::to_string(t) + " is not used, yet has " + std::to_string(pt.scanSizes[t * scans + k]) + " bytes in scan " + std::to_string(k));
        return;
      }
  }
  std::vector<std::uint32_t> have(tiles, 0);
  std::vector<double> error(tables.rd->fallbackDistortions.begin(), tables.rd->fallbackDistortions.end());
  std::vector<std::vector<std::uint64_t>> data(tiles);  // per tile: where each of its scans' data lies
  std::uint64_t offset = p.headerLength;
  double last_gain = INFINITY;
  for (std::size_t i = 0; i < p.stepCount; ++i) {
    const std::size_t t = pt.steps[2 * i], n = pt.steps[2 * i + 1];
    const std::string step = "step " + std::to_string(i) + " (tile " + std::to_string(t) + ", " + std::to_string(n) + " scans)";
    if (t >= tiles || !tables.used[t] || n <= have[t] || n > scans) {
      sink.add(10, at + "/steps", step + ": must name a used tile and more of its scans than before, at most " + std::to_string(scans));
      return;
    }
    std::uint64_t bytes = 0;
    for (std::size_t k = have[t]; k < n; ++k) {
      data[t].push_back(offset + bytes);
      bytes += pt.scanSizes[t * scans + k];
    }
    const double e = pt.stepDistortions[i];
    if (!std::isfinite(e) || !(e < error[t]) || bytes == 0) {
      sink.add(10, at + "/stepDistortions", step + ": must bring bytes and lower the tile's distortion (" + std::to_string(error[t]) + " before, " + std::to_string(e) + " after)");
      return;
    }
    // The order: gain per byte never rises (float32 tables round; a relative 1e-5 is accepted).
    const double gain = (error[t] - e) / double(bytes);
    if (gain > last_gain * (1 + 1e-5)) {
      sink.add(10, at + "/steps", step + ": gains " + std::to_string(gain) + " per byte, more than the step before (" + std::to_string(last_gain) + ")");
      return;
    }
    last_gain = gain;
    have[t] = std::uint32_t(n);
    error[t] = e;
    offset += bytes;
  }
  if (offset != p.byteLength) {
    sink.add(10, at + "/byteLength", std::to_string(p.byteLength) + " bytes, but the header and the steps' scans come to " + std::to_string(offset));
    return;
  }
  ConfinedFolder confined(folder);
  ++sink.result().filesChecked;
  const std::uint64_t size = file_size_or_max(confined, folder / p.uri);
  if (size != p.byteLength) {
    sink.add(10, at + "/uri", size == UINT64_MAX ? "'" + p.uri + "' does not exist" : "'" + p.uri + "' has " + std::to_string(size) + " bytes, byteLength says " + std::to_string(p.byteLength));
    return;
  }
  if (!options.deep) return;
  // Rule 12: every tile decodes at its rectangle's size after each of its steps.
  const std::vector<std::uint8_t> file = read_all(folder / p.uri);
  if (file.size() != p.byteLength) {
    sink.add(12, at + "/uri", "'" + p.uri + "' reads as " + std::to_string(file.size()) + " bytes, byteLength says " + std::to_string(p.byteLength));
    return;
  }
  JpegDecoder decoder;
  for (std::size_t i = 0; i < p.stepCount; ++i) {
    const std::size_t t = pt.steps[2 * i], n = pt.steps[2 * i + 1];
    std::vector<std::span<const std::uint8_t>> tile_scans;
    for (std::size_t k = 0; k < n; ++k) tile_scans.push_back(std::span<const std::uint8_t>(file).subspan(std::size_t(data[t][k]), pt.scanSizes[t * scans + k]));
    const TileRect r = tile_rect(tex, std::uint32_t(t));
    int w = 0, h = 0;
    std::string problem;
    try {
      decoder.decode(progressive_tile_jpeg(std::span<const std::uint8_t>(file).first(std::size_t(p.headerLength)), p.strips[pt.tileStrips[t]], tile_scans), 3, w, h);
      if (std::uint32_t(w) != r.width || std::uint32_t(h) != r.height)
        problem = "decodes at " + std::to_string(w) + "x" + std::to_string(h) + ", not " + std::to_string(r.width) + "x" + std::to_string(r.height);
    } catch (const std::exception& e) {
      problem = e.what();
    }
    ++sink.result().tilesDecoded;
    if (!problem.empty()) {
      sink.add(12, at + "/steps", "step " + std::to_string(i) + ", tile (" + std::to_string(r.column) + ", " + std::to_string(r.row) + ") after " + std::to_string(n) + " scans: " + problem);
      return;
    }
  }
}

}  // namespace texmesh
