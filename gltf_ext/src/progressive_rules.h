// Rules 10 to 12 for a tiled texture's progressive tiles (spec/README.md, ProgressiveTiles): the tables
// agree with each other and with the stream file, the stream is in falling gain per byte, and (deep)
// every tile decodes after each of its steps.
#pragma once

#include <filesystem>

#include "bundle_rules.h"
#include "texmesh/tile_tables.h"

namespace texmesh {

void check_progressive(const TiledTexture& texture, const TileTables& tables, std::size_t index, const std::filesystem::path& folder,
                       const ValidationOptions& options, RuleSink& sink);

}  // namespace texmesh
