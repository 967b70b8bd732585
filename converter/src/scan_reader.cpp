#include "texmesh/scan_reader.h"

#include <algorithm>
#include <cctype>

#include "texmesh/gltf_reader.h"
#include "texmesh/obj_reader.h"
#include "texmesh/ply_reader.h"
#include "texmesh/user_error.h"

namespace texmesh {

Scan read_scan(const std::filesystem::path& path, const ScanReadOptions& options, Progress& progress, const std::filesystem::path& scratch) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path.string(), 0, "file not found");
  if (extension == ".obj") return read_obj(path, options, progress);
  if (extension == ".gltf" || extension == ".glb") return read_gltf(path, options, progress, scratch);
  if (extension == ".ply") return read_ply(path, options, progress);
  throw InputError(path.string(), 0, "'" + extension + "' is not a scan format texmesh reads (.obj, .gltf, .glb, .ply)");
}

}  // namespace texmesh
