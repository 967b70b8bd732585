// The texture half of a bundle for one texture image (paper, section V): the reduced fallback JPEG the
// core shows, the fragment map, the quality ladder of every tile on disk, and per level the feature
// statistics and Gamma tables the streaming client looks its choices up in.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/image_io.h"
#include "texmesh/lod.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"
#include "texmesh/tile_options.h"
#include "texmesh/tile_tables.h"
#include "tile_grid.h"

namespace texmesh {

struct TextureTiling {
  TiledTexture record;  // buffer view fields still -1: the writer fills them when it stores the tables
  TileTables tables;
  std::string fallbackFile;  // inside the bundle folder
  int fallbackWidth = 0, fallbackHeight = 0;
};

// Grey stays grey, everything else becomes RGB; alpha is dropped (tile_texture checks it first): the
// pixels the tiles are encoded from. Pixels without alpha are returned as they came, not copied.
Pixels opaque_pixels(Pixels in);

// The ladder the options ask for (10, 15, ..., 100 when they name none); check_convert_options checked it.
std::vector<int> quality_ladder(const TileOptions& options);

// `primitives`: indices into lods.mesh.primitives of the primitives whose material uses `image`;
// `blended`: some of those materials blend (alpha matters). `tiles_folder` is relative to `bundle`
// (e.g. "tiles/0"); `stem` names the fallback file.
TextureTiling tile_texture(const TextureImage& image, const LodSet& lods, const std::vector<std::size_t>& primitives, bool blended,
                           const TileOptions& options, const std::filesystem::path& bundle, const std::string& stem,
                           const std::string& tiles_folder, Progress& progress);

}  // namespace texmesh
