// Reads a Wavefront OBJ scan with its MTL libraries and texture images into a Scan.
//
// Guarantees: every index is range-checked, every number finite; polygons are triangulated (concave ones
// too); vertices are split at UV and normal seams; normals are computed per smoothing group when the
// file has none. Paths in `mtllib` and `map_Kd` resolve against the file that names them and must stay
// inside the OBJ's folder unless allowed. Any problem throws InputError("file:line: problem").
#pragma once

#include <filesystem>

#include "texmesh/image_io.h"
#include "texmesh/scan_reader.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

// Throws InputError for any problem in the OBJ, its MTL files or its textures' headers, Cancelled when
// `progress` says stop. Texture pixels are not decoded here (only their headers are probed).
Scan read_obj(const std::filesystem::path& objPath, const ScanReadOptions& options, Progress& progress);

}  // namespace texmesh
