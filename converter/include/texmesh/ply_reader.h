// Reads a Stanford PLY scan (ASCII or binary) with the textures its `comment TextureFile` lines name,
// as photogrammetry tools write it, into a Scan.
//
// Guarantees: the same input rules as read_obj (texture paths confined to the scan's folder unless
// allowed, every index and number checked, counts the file cannot hold refused before allocation,
// one-line InputError on any problem); polygons triangulated and vertices welded by the OBJ reader's
// mesh builder; per-vertex or per-face-corner UVs; one material per texture (`texnumber` picks it);
// smooth normals computed when the file has none; vertex colours kept.
#pragma once

#include <filesystem>

#include "texmesh/progress.h"
#include "texmesh/scan.h"
#include "texmesh/scan_reader.h"

namespace texmesh {

// Throws InputError for any problem in the file or its textures' headers, Cancelled when `progress` says
// stop.
Scan read_ply(const std::filesystem::path& path, const ScanReadOptions& options, Progress& progress);

}  // namespace texmesh
