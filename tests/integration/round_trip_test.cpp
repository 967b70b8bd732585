// Convert, read the finest level back from the written files with tinygltf, and compare it with an
// independent reading of the same OBJ by tinyobjloader: the same triangles, positions and texture
// coordinates, material by material, in file order.
#include <gtest/gtest.h>
#include <tiny_obj_loader.h>

#include <cmath>
#include <map>

#include "../../converter/test/test_files.h"
#include "texmesh/accessor_data.h"
#include "texmesh/convert.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/level_reader.h"

namespace texmesh {
namespace {

struct Corner {
  float x, y, z, u, v;
};
using Triangles = std::vector<std::array<Corner, 3>>;

// Per material name, the triangles in file order as tinyobjloader reads them (v flipped to glTF's sense).
std::map<std::string, Triangles> reference_triangles(const std::filesystem::path& obj) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  EXPECT_TRUE(reader.ParseFromFile(obj.string(), config)) << reader.Error();
  const auto& attrib = reader.GetAttrib();
  std::map<std::string, Triangles> out;
  for (const auto& shape : reader.GetShapes()) {
    std::size_t at = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      EXPECT_EQ(shape.mesh.num_face_vertices[f], 3) << "round-trip inputs are all-triangle files";
      const int mat = shape.mesh.material_ids[f];
      const std::string name = mat < 0 ? "default" : reader.GetMaterials()[std::size_t(mat)].name;
      std::array<Corner, 3> t{};
      for (int k = 0; k < 3; ++k) {
        const auto& idx = shape.mesh.indices[at + std::size_t(k)];
        const auto vi = std::size_t(idx.vertex_index), ti = std::size_t(idx.texcoord_index);
        t[std::size_t(k)] = {attrib.vertices[3 * vi], attrib.vertices[3 * vi + 1], attrib.vertices[3 * vi + 2],
                             idx.texcoord_index < 0 ? 0 : attrib.texcoords[2 * ti],
                             idx.texcoord_index < 0 ? 0 : 1.0f - attrib.texcoords[2 * ti + 1]};
      }
      out[name].push_back(t);
      at += 3;
    }
  }
  return out;
}

// The finest level as a streaming client assembles it from the written files.
std::map<std::string, Triangles> bundle_triangles(const std::filesystem::path& core) {
  const tinygltf::Model m = load_gltf(core);
  const StreamingExtension ext = read_extension(m);
  const LevelGeometry g = read_level_geometry(m, ext, ext.levels.size() - 1);
  std::map<std::string, Triangles> out;
  for (const auto& p : g.primitives) {
    const auto& pos = g.positions;
    const auto& uv = g.texcoords;
    const auto& idx = p.indices;
    auto& tris = out[m.materials.at(std::size_t(p.material)).name];
    for (std::size_t t = 0; t < idx.size(); t += 3) {
      std::array<Corner, 3> tri{};
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t v = idx[t + k];
        tri[k] = {pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], uv[2 * v], uv[2 * v + 1]};
      }
      tris.push_back(tri);
    }
  }
  return out;
}

bool close(float a, float b) { return std::fabs(a - b) <= 1e-6f * std::max(1.0f, std::fabs(a)); }

class RoundTrip : public testing::TestWithParam<std::pair<const char*, bool>> {};

TEST_P(RoundTrip, SameTrianglesAndUvsPerMaterial) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const auto [relative, glb] = GetParam();
  const auto obj = test::shared_data() / "meshes" / relative;
  test::TempDir out;
  ConvertOptions options;
  options.input = obj;
  options.outputDir = out.path() / "bundle";
  options.glb = glb;
  SilentProgress progress;
  const ConvertResult result = convert(options, progress);

  const auto expected = reference_triangles(obj);
  const auto actual = bundle_triangles(result.coreFile);
  ASSERT_EQ(actual.size(), expected.size());
  for (const auto& [material, tris] : expected) {
    ASSERT_TRUE(actual.count(material)) << material;
    const Triangles& got = actual.at(material);
    ASSERT_EQ(got.size(), tris.size()) << material;
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (std::size_t k = 0; k < 3; ++k) {
        const Corner &a = tris[t][k], &b = got[t][k];
        ASSERT_TRUE(close(a.x, b.x) && close(a.y, b.y) && close(a.z, b.z)) << relative << " triangle " << t << " corner " << k;
        ASSERT_TRUE(close(a.u, b.u) && close(a.v, b.v)) << relative << " triangle " << t << " corner " << k << " uv";
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Scans, RoundTrip,
                         testing::Values(std::pair{"spot/spot.obj", false}, std::pair{"spot/spot.obj", true},
                                         std::pair{"ycb_banana/textured_simple_reoriented.obj", false},
                                         std::pair{"danish_statue_maria/Maria.obj", false},
                                         std::pair{"danish_statue_maria/Maria.obj", true},
                                         std::pair{"smithsonian_usnm_1145291/usnm_1145291.obj", false}),
                         [](const auto& param_info) {
                           std::string n = std::filesystem::path(param_info.param.first).stem().string() + (param_info.param.second ? "_glb" : "_gltf");
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace texmesh
