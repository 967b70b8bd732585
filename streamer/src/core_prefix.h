// An uncompressed core already holds the fallback level's vertices (spec rule 7: its attribute accessors
// are that level's vertex prefix byte for byte), so a client need not fetch the blocks of levels
// 0..fallbackLevel again (spec, "Streaming client", step 1): they are copied out of the core instead.
#pragma once

#include <tiny_gltf.h>

#include <set>

#include "texmesh/extension.h"

namespace texmesh {

// Fills the vertex-block buffers of levels 0..fallbackLevel from the core primitive's attributes and
// returns the buffers filled. Empty for a Draco core, or when any accessor differs in type or layout from
// what the copy needs (the blocks are then fetched as usual).
std::set<int> fill_fallback_blocks_from_core(tinygltf::Model& model, const StreamingExtension& ext);

}  // namespace texmesh
