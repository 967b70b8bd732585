// Wavefront MTL material libraries: the subset a textured scan needs (diffuse colour, opacity, diffuse map).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "byte_progress.h"

namespace texmesh {

struct MtlMaterial {
  std::string name;
  std::array<float, 3> diffuse{0.8f, 0.8f, 0.8f};  // Kd
  float opacity = 1.0f;                            // d, or 1 - Tr
  std::string diffuseMap;                          // map_Kd file name as written, '\' turned into '/'
  std::uint64_t diffuseMapLine = 0;
};

struct MtlLibrary {
  std::vector<MtlMaterial> materials;
  std::vector<std::string> notices;
};

// Parses UTF-8 MTL text; `progress` as for parse_obj.
MtlLibrary parse_mtl(std::string_view text, const std::string& file, const ByteProgressReport& progress = {});

}  // namespace texmesh
