#include "texmesh/progressive_tile.h"

namespace texmesh {

std::vector<std::uint64_t> progressive_step_bytes(const ProgressiveTables& tables, std::uint32_t scans) {
  std::vector<std::uint64_t> out;
  std::vector<std::uint32_t> have(tables.tileStrips.size(), 0);
  for (std::size_t i = 0; 2 * i + 1 < tables.steps.size(); ++i) {
    const std::size_t t = tables.steps[2 * i], n = tables.steps[2 * i + 1];
    std::uint64_t bytes = 0;
    for (std::size_t k = have[t]; k < n; ++k) bytes += tables.scanSizes[t * scans + k];
    have[t] = std::uint32_t(n);
    out.push_back(bytes);
  }
  return out;
}

std::vector<std::uint8_t> progressive_tile_jpeg(std::span<const std::uint8_t> header, const StreamStrip& strip,
                                                const std::vector<std::span<const std::uint8_t>>& scans) {
  std::vector<std::uint8_t> out;
  auto add = [&](std::span<const std::uint8_t> bytes) { out.insert(out.end(), bytes.begin(), bytes.end()); };
  add(header.subspan(std::size_t(strip.frame.offset), std::size_t(strip.frame.length)));
  for (std::size_t k = 0; k < scans.size() && k < strip.scanMarkers.size(); ++k) {
    add(header.subspan(std::size_t(strip.scanMarkers[k].offset), std::size_t(strip.scanMarkers[k].length)));
    add(scans[k]);
  }
  out.insert(out.end(), {0xFF, 0xD9});
  return out;
}

}  // namespace texmesh
