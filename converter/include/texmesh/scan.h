// The in-memory form of a textured scan after ingestion: one indexed triangle mesh whose vertices are
// already split at UV and normal seams, with one primitive per material. Plain data, no I/O.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace texmesh {

// An image file a material uses as its base colour. Pixels are read on demand (see image_io.h).
struct TextureImage {
  std::filesystem::path path;  // absolute, resolved against the MTL file's folder
  std::string format;          // "png", "jpeg", "tiff", ... (OpenImageIO's names)
  int width = 0;
  int height = 0;
  int channels = 0;
  int bitsPerChannel = 8;
};

struct Material {
  std::string name;
  std::array<float, 4> baseColorFactor{1.0f, 1.0f, 1.0f, 1.0f};
  int baseColorTexture = -1;  // index into Scan::textures, -1 = none
  // glTF's other factors, carried to the core as the scan had them (OBJ and PLY scans are dielectric and
  // lit diffusely: metallic 0, roughness 1).
  float metallicFactor = 0.0f;
  float roughnessFactor = 1.0f;
  std::array<float, 3> emissiveFactor{0.0f, 0.0f, 0.0f};
  // glTF's other maps, indices into Scan::mapImages (-1 = none). They use the base colour's texture
  // coordinates; the core carries them at a reduced size (TileOptions::mapSize), untiled and unstreamed.
  int normalTexture = -1;
  float normalScale = 1.0f;
  int occlusionTexture = -1;
  float occlusionStrength = 1.0f;  // 0..1
  int metallicRoughnessTexture = -1;
  int emissiveTexture = -1;
};

struct Primitive {
  std::uint32_t material = 0;          // index into Scan::materials
  std::vector<std::uint32_t> indices;  // triangle list into the mesh's vertices
};

struct TriangleMesh {
  std::vector<float> positions;  // xyz per vertex
  std::vector<float> normals;    // xyz per vertex, unit length
  std::vector<float> texcoords;  // uv per vertex in glTF orientation (v down), empty when the mesh has none
  std::vector<float> colors;     // rgb per vertex, empty when the file has none
  std::vector<Primitive> primitives;

  std::size_t vertexCount() const { return positions.size() / 3; }
  // Triangles over all primitives.
  std::size_t triangleCount() const {
    std::size_t n = 0;
    for (const auto& p : primitives) n += p.indices.size() / 3;
    return n;
  }
};

struct Scan {
  std::string name;  // from the input file's stem, used for output file names
  TriangleMesh mesh;
  std::vector<Material> materials;
  std::vector<TextureImage> textures;   // base colour textures: each is tiled and streamed
  std::vector<TextureImage> mapImages;  // the materials' other maps: each goes into the core, reduced
};

}  // namespace texmesh
