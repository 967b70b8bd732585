// PNG previews of per-tile values (feature density, quality) laid over a reduced copy of the texture.
#pragma once

#include <filesystem>
#include <vector>

#include "texmesh/image_io.h"
#include "tile_grid.h"

namespace texmesh {

// `values` in [0, 1] per tile, shown with a blue-to-red scale over `texture` (any size: a reduced copy of
// the grid's texture is best); unused tiles are grey.
void write_tile_preview(const std::filesystem::path& path, const Pixels& texture, const TileGrid& grid, const std::vector<double>& values,
                        const std::vector<std::uint8_t>& used);

}  // namespace texmesh
