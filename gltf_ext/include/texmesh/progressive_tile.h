// Reading the progressive stream (spec/README.md, "ProgressiveTiles"): where each step's data lies, and a
// tile's progressive JPEG made of the scans a reader holds. Shared by validate and the streaming client.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

// Bytes of each step: the data of the scans it adds to its tile. Needs tables whose values were checked
// (read_progressive_tables with check_values).
std::vector<std::uint64_t> progressive_step_bytes(const ProgressiveTables& tables, std::uint32_t scans);

// A tile's JPEG after the scans in `scans` (its data in each, first scan first): the strip's frame and,
// per scan, the strip's markers and the data, then EOI. `header`: the stream file's first headerLength
// bytes, which the strip's ranges point into (checked by the caller).
std::vector<std::uint8_t> progressive_tile_jpeg(std::span<const std::uint8_t> header, const StreamStrip& strip,
                                                const std::vector<std::span<const std::uint8_t>>& scans);

}  // namespace texmesh
