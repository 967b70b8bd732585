// The materials' maps beside the base colour (normal, occlusion, metallic-roughness, emissive). They are
// not tiled or streamed: the core carries each at a reduced size, so a standard loader shows them from the
// start and a streaming client keeps them as they came.
#pragma once

#include <filesystem>
#include <vector>

#include "core_model.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

// One image per scan.mapImages entry, in order: reduced so its longer side is at most `max_side`, alpha
// dropped, a baseline JPEG at full chroma resolution (map channels are independent data, not colour).
// Written to `bundle`/maps/ unless `embed` (the bytes then go into the GLB).
std::vector<ExportedImage> export_material_maps(const Scan& scan, int max_side, const std::filesystem::path& bundle, bool embed, Progress& progress);

}  // namespace texmesh
