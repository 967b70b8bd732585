#include "texmesh/progressive_tile.h"

#include <algorithm>

namespace texmesh {

std::vector<StreamStepPlace> progressive_step_places(const ProgressiveTiles& record, const ProgressiveTables& tables,
                                                     const std::vector<float>& fallback_distortions) {
  std::vector<StreamStepPlace> out;
  std::vector<std::uint32_t> have(tables.tileStrips.size(), 0);
  std::vector<double> error(fallback_distortions.begin(), fallback_distortions.end());
  std::uint64_t offset = record.headerLength;
  for (std::size_t i = 0; 2 * i + 1 < tables.steps.size(); ++i) {
    const std::size_t t = tables.steps[2 * i], n = tables.steps[2 * i + 1];
    StreamStepPlace step{offset, 0, 0};
    for (std::size_t k = have[t]; k < n; ++k) step.bytes += tables.scanSizes[t * record.scans + k];
    have[t] = std::uint32_t(n);
    step.gain = (error[t] - tables.stepDistortions[i]) / double(std::max<std::uint64_t>(1, step.bytes));
    error[t] = tables.stepDistortions[i];
    offset += step.bytes;
    out.push_back(step);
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
