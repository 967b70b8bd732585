// The rateDistortion tables of a tiled texture: the measured distortions, rounded to the float32 the
// bundle stores, and the lambda grid whose rows give every tile's equal-slope quality and their total
// bytes. The grid's slopes are chosen so that its totals step evenly (in log bytes) from every tile at its
// least distortion down to a 500th of those bytes: the client's resolution is the same at every
// budget.
#pragma once

#include <cstdint>
#include <vector>

#include "texmesh/tile_tables.h"

namespace texmesh {

// `sizes`, `distortions`: [quality][tiles]; `fallback`: [tiles]; `used`: [tiles]. Unused tiles get
// distortion 0 and ladder index 0 in every row; a used tile whose fallback beats what its bytes buy at a
// slope keeps the fallback there (kKeepFallback). `count`: the grid's size at most (equal slopes merge).
RateDistortionTables rate_distortion_tables(const std::vector<std::uint32_t>& sizes, const std::vector<double>& distortions,
                                            const std::vector<double>& fallback, const std::vector<std::uint8_t>& used, std::size_t qualities,
                                            std::uint32_t count);

}  // namespace texmesh
