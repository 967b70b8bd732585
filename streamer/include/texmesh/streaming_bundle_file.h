// A bundle on the local disk, loaded for streaming experiments: its extension and every tile table.
#pragma once

#include <filesystem>

#include "texmesh/experiments.h"

namespace texmesh {

// Throws UserError when the file is not a glTF, or carries no TEXMESH_adaptive_streaming textures.
StreamingBundle load_streaming_bundle(const std::filesystem::path& path);

}  // namespace texmesh
