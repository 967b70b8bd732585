// Reads a glTF 2.0 scan (.gltf with its files, or .glb) into a Scan, as public scans ship: the default
// scene's mesh primitives with their node transforms applied, KHR_draco_mesh_compression,
// EXT_meshopt_compression and KHR_mesh_quantization decoded, KHR_texture_transform applied to the UVs,
// base colour textures from files, data: URIs or buffer views.
//
// Guarantees: the same input rules as read_obj (files confined to the input's folder unless allowed,
// every index and size checked, one-line InputError on any problem); triangles only (strips and fans
// become lists; points and lines are left out with a notice); equal positions, UVs and normals shared and
// vertices welded by the same mesh builder as OBJ; a primitive without normals gets smooth ones (glTF
// viewers shade it flat, which would split every vertex and leave no level to remove). A bundle that already
// carries TEXMESH_adaptive_streaming is refused. Embedded images are written to `scratch` (a folder the
// caller owns and removes) so that every texture is a file, as the tiler reads it.
#pragma once

#include <filesystem>

#include "texmesh/scan_reader.h"
#include "texmesh/progress.h"
#include "texmesh/scan.h"

namespace texmesh {

// `path`: a .gltf or .glb file. Throws InputError (one line, the file named) for anything it cannot read
// or refuses, UserError for an option the scan breaks, Cancelled when `progress` says stop.
Scan read_gltf(const std::filesystem::path& path, const ScanReadOptions& options, Progress& progress, const std::filesystem::path& scratch);

}  // namespace texmesh
