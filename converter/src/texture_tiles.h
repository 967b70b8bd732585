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
#include "jpeg_ladder.h"
#include "progressive_strip.h"
#include "tile_grid.h"

namespace texmesh {

struct TextureTiling {
  TiledTexture record;  // buffer view fields still -1: the writer fills them when it stores the tables
  TileTables tables;
  std::string fallbackFile;  // inside the bundle folder
  int fallbackWidth = 0, fallbackHeight = 0;
  std::vector<std::uint64_t> decodedStreams;  // the ladder's (LadderResult), for the self-check
};

// Grey stays grey, everything else becomes RGB; alpha is dropped (draft_texture checks it first): the
// pixels the tiles are encoded from. Pixels without alpha are returned as they came, not copied.
Pixels opaque_pixels(Pixels in);

// The ladder the options ask for (10, 15, ..., 100 when they name none); check_convert_options checked it.
std::vector<int> quality_ladder(const TileOptions& options);

// What a texture's tiling needs of the scan alone, not of its levels: decoded, its used tiles as the
// finest level (the scan's own triangles) reaches them, the texel weights, the whole ladder on disk with
// its sizes and distortions, and the fallback JPEG with each used tile's distortion at it. The converter
// makes it beside the level chain.
struct TextureDraft {
  Pixels pixels;  // opaque: grey or RGB
  TileGrid grid;
  TiledTexture record;  // the grid and the URI templates; scales and tables come with finish_texture
  std::vector<std::uint8_t> used;
  std::vector<float> weights;
  LadderResult ladder;
  std::string fallbackFile;  // inside the bundle folder
  int fallbackWidth = 0, fallbackHeight = 0;
  std::vector<std::uint8_t> fallbackShown;  // the fallback JPEG decoded, fallbackWidth x fallbackHeight
  std::vector<double> fallbackDistortions;  // per tile, 0 for unused ones
  std::string tilesFolder;                  // inside the bundle folder
  StripCoding streamCoding;                 // of the progressive tiles, when the options ask for them
};

// `primitives`: indices into mesh.primitives of the primitives whose material uses `image`; `blended`:
// some of those materials blend (alpha matters). `tiles_folder` is relative to `bundle` (e.g. "tiles/0");
// `stem` names the fallback file. `ladder_workers`, when given, limits how many of the ladder's workers
// encode at once.
TextureDraft draft_texture(const TextureImage& image, const TriangleMesh& mesh, const std::vector<std::size_t>& primitives, bool blended,
                           const TileOptions& options, const std::filesystem::path& bundle, const std::string& stem,
                           const std::string& tiles_folder, Progress& progress, WorkerLimit* ladder_workers = nullptr);

// The rest, once the levels exist: the tiles coarser levels reach too (the ladder made again if they
// add any), per level the feature statistics and Gamma tables, and the rate-distortion tables.
// `lods` is the level chain of the mesh the draft was made from.
TextureTiling finish_texture(TextureDraft draft, const LodSet& lods, const std::vector<std::size_t>& primitives, const TileOptions& options,
                             const std::filesystem::path& bundle, const std::string& stem, Progress& progress);

}  // namespace texmesh
