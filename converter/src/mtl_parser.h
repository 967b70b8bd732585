// Wavefront MTL material libraries: the subset a textured scan needs (diffuse colour, opacity, diffuse map).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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

MtlLibrary parse_mtl(std::string_view text, const std::string& file);

}  // namespace texmesh
