// Reading the progressive stream (spec/README.md, "ProgressiveTiles"): where each step's data lies, and a
// tile's progressive JPEG made of the scans a reader holds. Shared by validate and the streaming client.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

// One step of the stream as the file lays it out: where its data (the scans it adds to its tile) lies, how
// long it is, and what it gains per byte: its tile's distortion before it (the fallback's at its first)
// less after it, over its bytes. The order's own figures, from the tables alone.
struct StreamStepPlace {
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
  double gain = 0;
};

// Every step's place. Needs tables whose values were checked (read_progressive_tables with check_values).
std::vector<StreamStepPlace> progressive_step_places(const ProgressiveTiles& record, const ProgressiveTables& tables,
                                                     const std::vector<float>& fallback_distortions);

// A tile's JPEG after the scans in `scans` (its data in each, first scan first): the strip's frame and,
// per scan, the strip's markers and the data, then EOI. `header`: the stream file's first headerLength
// bytes, which the strip's ranges point into (checked by the caller).
std::vector<std::uint8_t> progressive_tile_jpeg(std::span<const std::uint8_t> header, const StreamStrip& strip,
                                                const std::vector<std::span<const std::uint8_t>>& scans);

}  // namespace texmesh
