#include "texmesh/gltf_reader.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

#include "scan_compare.h"
#include "test_files.h"
#include "texmesh/extension.h"
#include "texmesh/image_io.h"
#include "texmesh/obj_reader.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

using nlohmann::json;
using test::RecordingProgress;
using test::TempDir;
using test::diagonal;
using test::every_vertex_matches;
using test::uv_range;

constexpr int kFloat = 5126, kUShort = 5123, kUInt = 5125;

// A glTF written by hand: one external buffer, views and accessors appended as the test needs them.
class HandMadeGltf {
 public:
  HandMadeGltf() {
    doc_ = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", json::array()}}}}, {"nodes", json::array()},
            {"meshes", json::array()}, {"accessors", json::array()}, {"bufferViews", json::array()}};
  }
  json& doc() { return doc_; }

  int view(const void* data, std::size_t bytes) {
    while (bin_.size() % 4) bin_.push_back(0);
    doc_["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}});
    bin_.insert(bin_.end(), static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + bytes);
    return int(doc_["bufferViews"].size() - 1);
  }
  int accessor(json a) {
    doc_["accessors"].push_back(std::move(a));
    return int(doc_["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& v, const char* type, int components) {
    return accessor({{"bufferView", view(v.data(), v.size() * 4)}, {"componentType", kFloat}, {"count", v.size() / std::size_t(components)}, {"type", type}});
  }
  int indices(const std::vector<std::uint32_t>& v) {
    return accessor({{"bufferView", view(v.data(), v.size() * 4)}, {"componentType", kUInt}, {"count", v.size()}, {"type", "SCALAR"}});
  }
  // A mesh of one primitive; returns the mesh index.
  int mesh(json primitive) {
    doc_["meshes"].push_back({{"primitives", {std::move(primitive)}}});
    return int(doc_["meshes"].size() - 1);
  }
  int node(json n, bool root = true) {
    doc_["nodes"].push_back(std::move(n));
    const int index = int(doc_["nodes"].size() - 1);
    if (root) doc_["scenes"][0]["nodes"].push_back(index);
    return index;
  }
  std::filesystem::path write(const TempDir& dir, const std::string& name = "scan.gltf") {
    json d = doc_;
    d["buffers"] = {{{"uri", "scan.bin"}, {"byteLength", bin_.size()}}};
    dir.write("scan.bin", std::string(bin_.begin(), bin_.end()));
    return dir.write(name, d.dump());
  }

 private:
  json doc_;
  std::vector<std::uint8_t> bin_;
};

// The unit triangle in z = 0 with +z normals and UVs (0,0), (1,0), (0,1).
json triangle_primitive(HandMadeGltf& g) {
  const int pos = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
  const int nrm = g.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int uv = g.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
  return {{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}}, {"indices", g.indices({0, 1, 2})}};
}

Scan read(const std::filesystem::path& p, const TempDir& dir, RecordingProgress& progress, ScanReadOptions options = {}) {
  return read_gltf(p, options, progress, dir.path() / "scratch");
}

std::string error_of(const std::filesystem::path& p, const TempDir& dir, ScanReadOptions options = {}) {
  RecordingProgress progress;
  try {
    read(p, dir, progress, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::array<float, 3> position(const Scan& s, std::uint32_t v) { return {s.mesh.positions[3 * v], s.mesh.positions[3 * v + 1], s.mesh.positions[3 * v + 2]}; }

bool has_position(const Scan& s, std::array<float, 3> p, float tol = 1e-5f) {
  for (std::uint32_t v = 0; v < s.mesh.vertexCount(); ++v) {
    const auto q = position(s, v);
    if (std::abs(q[0] - p[0]) < tol && std::abs(q[1] - p[1]) < tol && std::abs(q[2] - p[2]) < tol) return true;
  }
  return false;
}

// The winding's normal of every triangle, dotted with its corners' stored normals: positive = agree.
double worst_winding_agreement(const Scan& s) {
  double worst = 1;
  for (const Primitive& p : s.mesh.primitives)
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
      const auto a = position(s, p.indices[t]), b = position(s, p.indices[t + 1]), c = position(s, p.indices[t + 2]);
      const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int k = 0; k < 3; ++k) {
        const float* sn = &s.mesh.normals[3 * p.indices[t + std::size_t(k)]];
        worst = std::min(worst, (n[0] * sn[0] + n[1] * sn[1] + n[2] * sn[2]) / len);
      }
    }
  return worst;
}

TEST(GltfReader, NodeTransformsPlaceEveryInstanceOfAMesh) {
  TempDir dir;
  HandMadeGltf g;
  const int mesh = g.mesh(triangle_primitive(g));
  // Parent moved by +10 x; its child turned 90 degrees about z and scaled 2: (1,0,0) lands at (10,2,0).
  const double h = std::sqrt(0.5);
  const int child = g.node({{"mesh", mesh}, {"rotation", {0, 0, h, h}}, {"scale", {2, 2, 2}}}, false);
  g.node({{"translation", {10, 0, 0}}, {"children", {child}}});
  // A second instance by matrix (column-major): translated by (0, 0, 5).
  g.node({{"mesh", mesh}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}});
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  EXPECT_EQ(s.mesh.triangleCount(), 2u);
  EXPECT_TRUE(has_position(s, {10, 0, 0}));
  EXPECT_TRUE(has_position(s, {10, 2, 0}));
  EXPECT_TRUE(has_position(s, {8, 0, 0}));
  EXPECT_TRUE(has_position(s, {1, 0, 5}));
  EXPECT_FALSE(has_position(s, {1, 0, 0}));
  EXPECT_GT(worst_winding_agreement(s), 0.99);
}

TEST(GltfReader, GpuInstancingPlacesEveryInstanceAtTheNodesTransform) {
  TempDir dir;
  HandMadeGltf g;
  const int mesh = g.mesh(triangle_primitive(g));
  // Three instances under a node moved by +10 z: one at the node, one moved by +4 x, one turned 90
  // degrees about z and scaled 3 (ROTATION as normalized shorts, as gltfpack writes it).
  const int translation = g.floats({0, 0, 0, 4, 0, 0, 0, 0, 0}, "VEC3", 3);
  const std::int16_t r = 23170;  // sqrt(1/2) * 32767
  const std::vector<std::int16_t> rotations{0, 0, 0, 32767, 0, 0, 0, 32767, 0, 0, r, r};
  const int rotation = g.accessor({{"bufferView", g.view(rotations.data(), rotations.size() * 2)}, {"componentType", 5122}, {"normalized", true},
                                   {"count", 3}, {"type", "VEC4"}});
  const int scale = g.floats({1, 1, 1, 1, 1, 1, 3, 3, 3}, "VEC3", 3);
  g.node({{"mesh", mesh}, {"translation", {0, 0, 10}},
          {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", translation}, {"ROTATION", rotation}, {"SCALE", scale}}}}}}}});
  g.doc()["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
  g.doc()["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  EXPECT_EQ(s.mesh.triangleCount(), 3u);
  EXPECT_TRUE(has_position(s, {1, 0, 10}));
  EXPECT_TRUE(has_position(s, {5, 0, 10}));
  EXPECT_TRUE(has_position(s, {0, 3, 10}, 1e-3f));
  EXPECT_TRUE(has_position(s, {-3, 0, 10}, 1e-3f));
  EXPECT_FALSE(has_position(s, {1, 0, 0}));
  EXPECT_GT(worst_winding_agreement(s), 0.99);

  // Attributes that disagree on the count, or of the wrong type, are refused with one line.
  HandMadeGltf bad;
  const int two = bad.floats({0, 0, 0, 1, 1, 1}, "VEC3", 3), three = bad.floats({1, 1, 1, 1, 1, 1, 1, 1, 1}, "VEC3", 3);
  bad.node({{"mesh", bad.mesh(triangle_primitive(bad))},
            {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", two}, {"SCALE", three}}}}}}}});
  const std::string e = error_of(bad.write(dir, "bad.gltf"), dir);
  EXPECT_NE(e.find("node 0 (EXT_mesh_gpu_instancing): SCALE has 3 instances, the other attributes 2"), std::string::npos) << e;
  HandMadeGltf wrong;
  const int vec2 = wrong.floats({0, 0, 1, 1}, "VEC2", 2);
  wrong.node({{"mesh", wrong.mesh(triangle_primitive(wrong))}, {"extensions", {{"EXT_mesh_gpu_instancing", {{"attributes", {{"TRANSLATION", vec2}}}}}}}});
  const std::string f = error_of(wrong.write(dir, "wrong.gltf"), dir);
  EXPECT_NE(f.find("TRANSLATION is not a VEC3 accessor"), std::string::npos) << f;
}

TEST(GltfReader, AMirroringTransformTurnsTheWindingSoFacesStayOutward) {
  TempDir dir;
  HandMadeGltf g;
  g.node({{"mesh", g.mesh(triangle_primitive(g))}, {"scale", {-1, 1, 1}}});
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  EXPECT_TRUE(has_position(s, {-1, 0, 0}));
  EXPECT_GT(worst_winding_agreement(s), 0.99);  // without the turn, every face would point against its normals
}

TEST(GltfReader, StripsAndFansBecomeTriangleListsWithTheirWinding) {
  for (const int mode : {5, 6}) {
    TempDir dir;
    HandMadeGltf g;
    // Five points in z = 0: a zigzag for the strip, a half disc around the origin for the fan.
    const std::vector<float> pos = mode == 5 ? std::vector<float>{0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 0}
                                             : std::vector<float>{0, 0, 0, 1, 0, 0, 0.7f, 0.7f, 0, 0, 1, 0, -0.7f, 0.7f, 0};
    std::vector<float> nrm;
    for (int i = 0; i < 5; ++i) nrm.insert(nrm.end(), {0, 0, mode == 5 ? -1.0f : 1.0f});  // the zigzag as listed faces -z
    g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", g.floats(pos, "VEC3", 3)}, {"NORMAL", g.floats(nrm, "VEC3", 3)}}}, {"mode", mode}})}});
    RecordingProgress progress;
    const Scan s = read(g.write(dir), dir, progress);
    EXPECT_EQ(s.mesh.triangleCount(), 3u) << "mode " << mode;
    EXPECT_GT(worst_winding_agreement(s), 0.99) << "mode " << mode;
  }
}

TEST(GltfReader, PointsAndLinesAreLeftOutWithANoticeAndAloneAreAnError) {
  TempDir dir;
  HandMadeGltf g;
  const int points = g.mesh({{"attributes", {{"POSITION", g.floats({0, 0, 0, 1, 1, 1}, "VEC3", 3)}}}, {"mode", 0}});
  g.node({{"mesh", points}});
  EXPECT_NE(error_of(g.write(dir), dir).find("no triangles to convert"), std::string::npos);
  g.node({{"mesh", g.mesh(triangle_primitive(g))}});
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  EXPECT_EQ(s.mesh.triangleCount(), 1u);
  EXPECT_TRUE(progress.said("ignored 1 point or line primitive(s)"));
}

TEST(GltfReader, QuantizedAndSparseAccessorsReadAsTheirValues) {
  TempDir dir;
  HandMadeGltf g;
  // KHR_mesh_quantization: positions as whole unsigned shorts, scaled by the node; UVs normalized.
  const std::vector<std::uint16_t> pos{0, 0, 0, 100, 0, 0, 0, 100, 0};
  const std::vector<std::uint16_t> uv{0, 0, 65535, 0, 0, 65535};
  const int p = g.accessor({{"bufferView", g.view(pos.data(), 18)}, {"componentType", kUShort}, {"count", 3}, {"type", "VEC3"}});
  const int t = g.accessor({{"bufferView", g.view(uv.data(), 12)}, {"componentType", kUShort}, {"count", 3}, {"type", "VEC2"}, {"normalized", true}});
  // A sparse accessor: no view of its own (zeros), elements 1 and 2 substituted.
  const std::vector<std::uint32_t> which{1, 2};
  const std::vector<float> value{0, 1, 3, 0, 0, 7};
  const int offsets = g.accessor({{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"},
                                  {"sparse", {{"count", 2}, {"indices", {{"bufferView", g.view(which.data(), 8)}, {"componentType", kUInt}}},
                                              {"values", {{"bufferView", g.view(value.data(), 24)}}}}}});
  g.doc()["extensionsUsed"] = {"KHR_mesh_quantization"};
  g.doc()["extensionsRequired"] = {"KHR_mesh_quantization"};
  g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", p}, {"TEXCOORD_0", t}}}})}, {"scale", {0.01, 0.01, 0.01}}});
  g.node({{"mesh", g.mesh({{"attributes", {{"POSITION", offsets}}}})}});
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  EXPECT_TRUE(has_position(s, {1, 0, 0}));
  EXPECT_TRUE(has_position(s, {0, 1, 0}));
  EXPECT_TRUE(has_position(s, {0, 0, 7}));
  EXPECT_TRUE(has_position(s, {0, 1, 3}));
  EXPECT_TRUE(progress.said("no normals; computed smooth ones"));
}

TEST(GltfReader, TextureTransformAndItsUvSetAreApplied) {
  TempDir dir;
  HandMadeGltf g;
  Pixels px{4, 4, 3, std::vector<std::uint8_t>(48, 128)};
  write_png(dir.path() / "base.png", px);
  json prim = triangle_primitive(g);
  prim["attributes"]["TEXCOORD_1"] = g.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
  prim["attributes"].erase("TEXCOORD_0");
  prim["material"] = 0;
  // uv' = offset + R(rotation) S uv, on set 1 (the transform's texCoord wins over the reference's).
  g.doc()["materials"] = {{{"pbrMetallicRoughness",
                            {{"baseColorTexture",
                              {{"index", 0}, {"texCoord", 0},
                               {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0.25}}, {"scale", {0.5, 0.5}}, {"rotation", M_PI / 2}, {"texCoord", 1}}}}}}}}}}};
  g.doc()["textures"] = {{{"source", 0}}};
  g.doc()["images"] = {{{"uri", "base.png"}}};
  g.doc()["extensionsUsed"] = {"KHR_texture_transform"};
  g.node({{"mesh", g.mesh(prim)}});
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  ASSERT_EQ(s.textures.size(), 1u);
  ASSERT_EQ(s.mesh.texcoords.size(), 6u);
  // (1,0) -> scale (0.5,0) -> rotate by 90 degrees as glTF's matrix does: (0,-0.5) -> + offset (0.5,-0.25).
  std::vector<std::array<float, 2>> uvs;
  for (std::size_t i = 0; i < 6; i += 2) uvs.push_back({s.mesh.texcoords[i], s.mesh.texcoords[i + 1]});
  auto has_uv = [&](float u, float v) {
    for (const auto& q : uvs)
      if (std::abs(q[0] - u) < 1e-5f && std::abs(q[1] - v) < 1e-5f) return true;
    return false;
  };
  EXPECT_TRUE(has_uv(0.5f, 0.25f));
  EXPECT_TRUE(has_uv(0.5f, -0.25f));
  EXPECT_TRUE(has_uv(1.0f, 0.25f));
}

// Maps on the base colour's UVs are carried (one image read once, however many slots use it); a map on
// other UVs is left out with a notice, as the bundle keeps one set.
TEST(GltfReader, MaterialMapsOnTheBaseColoursUvsAreCarried) {
  TempDir dir;
  HandMadeGltf g;
  Pixels px{4, 4, 3, std::vector<std::uint8_t>(48, 128)};
  for (const char* name : {"base.png", "normal.png", "orm.png", "glow.png"}) write_png(dir.path() / name, px);
  json prim = triangle_primitive(g);
  prim["attributes"]["TEXCOORD_1"] = g.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
  prim["material"] = 0;
  g.doc()["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 2}}}}},
                           {"normalTexture", {{"index", 1}, {"scale", 0.7}}},
                           {"occlusionTexture", {{"index", 2}, {"strength", 0.4}}},
                           {"emissiveTexture", {{"index", 3}, {"texCoord", 1}}}}};
  g.doc()["textures"] = {{{"source", 0}}, {{"source", 1}}, {{"source", 2}}, {{"source", 3}}};
  g.doc()["images"] = {{{"uri", "base.png"}}, {{"uri", "normal.png"}}, {{"uri", "orm.png"}}, {{"uri", "glow.png"}}};
  g.node({{"mesh", g.mesh(prim)}});
  RecordingProgress progress;
  const Scan s = read(g.write(dir), dir, progress);
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  ASSERT_EQ(s.mapImages.size(), 2u);
  EXPECT_EQ(s.mapImages[std::size_t(m.normalTexture)].path.filename(), "normal.png");
  EXPECT_FLOAT_EQ(m.normalScale, 0.7f);
  EXPECT_EQ(m.occlusionTexture, m.metallicRoughnessTexture) << "one image, read once";
  EXPECT_EQ(s.mapImages[std::size_t(m.occlusionTexture)].path.filename(), "orm.png");
  EXPECT_FLOAT_EQ(m.occlusionStrength, 0.4f);
  EXPECT_EQ(m.emissiveTexture, -1);
  EXPECT_TRUE(progress.said("emissive maps are left out (their factors are kept): its texture coordinates differ from the base colour's")) << progress.notices.size();
  // A map whose image is missing is left out too; the base colour's would be an error.
  std::filesystem::remove(dir.path() / "normal.png");
  RecordingProgress again;
  EXPECT_EQ(read(g.write(dir), dir, again).materials[0].normalTexture, -1);
  EXPECT_TRUE(again.said("the normal map of material 'material_0' is left out"));
}

TEST(GltfReader, EmbeddedImagesBecomeFilesWithTheSamePixels) {
  TempDir dir;
  Pixels px{8, 4, 3, {}};
  for (int i = 0; i < 8 * 4 * 3; ++i) px.data.push_back(std::uint8_t(i * 7));
  write_png(dir.path() / "source.png", px);
  const std::vector<std::uint8_t> png = test::file_bytes(dir.path() / "source.png");
  std::filesystem::remove(dir.path() / "source.png");
  for (const bool data_uri : {false, true}) {
    HandMadeGltf g;
    json prim = triangle_primitive(g);
    prim["material"] = 0;
    g.doc()["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc()["textures"] = {{{"source", 0}}};
    if (data_uri) {
      static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      std::string text;
      for (std::size_t i = 0; i < png.size(); i += 3) {
        const std::uint32_t n = (std::uint32_t(png[i]) << 16) | (i + 1 < png.size() ? std::uint32_t(png[i + 1]) << 8 : 0) | (i + 2 < png.size() ? png[i + 2] : 0);
        text += b64[(n >> 18) & 63];
        text += b64[(n >> 12) & 63];
        text += i + 1 < png.size() ? b64[(n >> 6) & 63] : '=';
        text += i + 2 < png.size() ? b64[n & 63] : '=';
      }
      g.doc()["images"] = {{{"uri", "data:image/png;base64," + text}}};
    } else {
      g.doc()["images"] = {{{"bufferView", g.view(png.data(), png.size())}, {"mimeType", "image/png"}, {"name", "albedo"}}};
    }
    g.node({{"mesh", g.mesh(prim)}});
    RecordingProgress progress;
    const Scan s = read(g.write(dir), dir, progress);
    ASSERT_EQ(s.textures.size(), 1u) << (data_uri ? "data: URI" : "buffer view");
    EXPECT_EQ(s.textures[0].path.parent_path(), dir.path() / "scratch");
    if (!data_uri) {
      EXPECT_EQ(s.textures[0].path.filename(), "albedo.png");
    }
    EXPECT_EQ(load_pixels(s.textures[0]).data, px.data);
  }
}

TEST(GltfReader, RefusesWhatItCannotReadWithOneLine) {
  TempDir dir;
  auto base = [&] {
    HandMadeGltf g;
    g.node({{"mesh", g.mesh(triangle_primitive(g))}});
    return g;
  };
  {
    HandMadeGltf g = base();
    g.doc()["extensionsUsed"] = {kExtensionName};
    g.doc()["extensions"] = {{kExtensionName, json::object()}};
    EXPECT_NE(error_of(g.write(dir), dir).find("is already a texmesh bundle"), std::string::npos);
  }
  {
    HandMadeGltf g = base();
    g.doc()["extensionsUsed"] = {"KHR_texture_basisu"};
    g.doc()["extensionsRequired"] = {"KHR_texture_basisu"};
    EXPECT_NE(error_of(g.write(dir), dir).find("requires extension KHR_texture_basisu"), std::string::npos);
  }
  {
    HandMadeGltf g = base();
    g.doc()["nodes"][0]["children"] = {0};  // a node that is its own child
    EXPECT_NE(error_of(g.write(dir), dir).find("node 0 is reached twice"), std::string::npos);
  }
  {
    HandMadeGltf g;  // a chain of 100000 nested nodes: refused, not a stack overflow
    const int mesh = g.mesh(triangle_primitive(g));
    for (int i = 0; i < 100000; ++i) g.node({{"children", {i + 1}}}, i == 0);
    g.node({{"mesh", mesh}}, false);
    EXPECT_NE(error_of(g.write(dir), dir).find("is nested deeper than 512 levels"), std::string::npos);
  }
  {
    HandMadeGltf g;  // one mesh of 2^24 vertices (no buffer view: zeros) shown by 9 nodes
    const float pad = 0;
    g.view(&pad, 4);  // a buffer of some bytes (tinygltf refuses an empty file)
    const int zeros = g.accessor({{"componentType", kFloat}, {"count", 1 << 24}, {"type", "VEC3"}});
    const int mesh = g.mesh({{"attributes", {{"POSITION", zeros}}}});
    for (int i = 0; i < 9; ++i) g.node({{"mesh", mesh}});
    const std::string e = error_of(g.write(dir), dir);
    EXPECT_NE(e.find("the default scene places 150994944 vertices"), std::string::npos) << e;
    HandMadeGltf h;  // an accessor without a view larger than any sparse base
    h.view(&pad, 4);
    h.node({{"mesh", h.mesh({{"attributes", {{"POSITION", h.accessor({{"componentType", kFloat}, {"count", (1 << 24) + 1}, {"type", "VEC3"}})}}}})}});
    const std::string f = error_of(h.write(dir), dir);
    EXPECT_NE(f.find("elements without a buffer view"), std::string::npos) << f;
  }
  {
    HandMadeGltf g;
    json prim = triangle_primitive(g);
    prim["indices"] = g.indices({0, 1, 3});
    g.node({{"mesh", g.mesh(prim)}});
    EXPECT_NE(error_of(g.write(dir), dir).find("index 3 is past its 3 vertices"), std::string::npos);
  }
  for (const std::string uri : {"../outside.png", "missing.png"}) {
    HandMadeGltf g;
    json prim = triangle_primitive(g);
    prim["material"] = 0;
    g.doc()["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    g.doc()["textures"] = {{{"source", 0}}};
    g.doc()["images"] = {{{"uri", uri}}};
    g.node({{"mesh", g.mesh(prim)}});
    const auto file = g.write(dir);
    const std::string e = error_of(file, dir);
    EXPECT_NE(e.find(uri == "missing.png" ? "not found (set read.allowMissingTexture" : "is outside the input's folder"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);
    if (uri == "missing.png") {
      ScanReadOptions lenient;
      lenient.allowMissingTexture = true;
      RecordingProgress progress;
      const Scan s = read(file, dir, progress, lenient);
      EXPECT_TRUE(s.textures.empty());
      EXPECT_TRUE(progress.said("becomes flat"));
    }
  }
  {
    HandMadeGltf g = base();
    const auto file = g.write(dir);
    dir.write("scan.bin", "short");  // the buffer's file is shorter than it declares
    const std::string e = error_of(file, dir);
    EXPECT_EQ(e.rfind(file.string() + ": ", 0), 0u) << e;
    EXPECT_NE(e.find("bytes, but its buffer declares"), std::string::npos) << e;
  }
}

// --- Scans as another tool exports them: gltfpack's GLB and glTF of the shared OBJ scans. ---

class ExportedByGltfpack : public testing::TestWithParam<const char*> {};

TEST_P(ExportedByGltfpack, ReadsAsTheObjItCameFrom) {
  TEXMESH_REQUIRE_SHARED_DATA();
  if (std::system("gltfpack -v >/dev/null 2>&1") != 0) GTEST_SKIP() << "gltfpack is not installed (scripts/install-deps.sh installs it)";
  const std::filesystem::path obj = test::shared_data() / "meshes" / GetParam();
  SilentProgress quiet;
  const Scan reference = read_obj(obj, {}, quiet);
  // Default (14-bit positions, 12-bit UVs, KHR_mesh_quantization + KHR_texture_transform), meshopt-compressed, and plain.
  for (const std::string flags : {"", "-c", "-noq"}) {
    for (const std::string extension : {".glb", ".gltf"}) {
      TempDir dir;
      const auto out = dir.path() / ("exported" + extension);
      const std::string command = "gltfpack -i '" + obj.string() + "' -o '" + out.string() + "' " + flags + " >/dev/null 2>&1";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
      // gltfpack's .gltf names the OBJ's texture by its file name and leaves copying it to the user.
      for (const TextureImage& t : reference.textures) std::filesystem::copy_file(t.path, dir.path() / t.path.filename());
      RecordingProgress progress;
      const Scan s = read_gltf(out, {}, progress, dir.path() / "scratch");
      const std::string what = std::string(GetParam()) + " " + flags + extension;
      EXPECT_EQ(s.mesh.triangleCount(), reference.mesh.triangleCount()) << what;
      ASSERT_EQ(s.textures.size(), reference.textures.size()) << what;
      for (std::size_t t = 0; t < s.textures.size(); ++t) EXPECT_EQ(load_pixels(s.textures[t]).data, load_pixels(reference.textures[t]).data) << what;
      // gltfpack's steps: 14 bits over the largest extent for positions, 12 over the UV range.
      const bool quantized = flags != "-noq";
      const double tol = quantized ? diagonal(reference) / 16383.0 : 1e-6 * diagonal(reference);
      const double uv_tol = quantized ? std::max(1.0, uv_range(reference)) / 4095 : 1e-6;
      EXPECT_TRUE(every_vertex_matches(reference, s, tol, uv_tol)) << what;
      EXPECT_TRUE(every_vertex_matches(s, reference, tol, uv_tol)) << what;
      EXPECT_LE(s.mesh.vertexCount(), reference.mesh.vertexCount()) << what;  // quantization may merge, never split
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedScans, ExportedByGltfpack,
                         testing::Values("spot/spot.obj", "ycb_banana/textured_simple_reoriented.obj", "danish_statue_maria/Maria.obj"),
                         [](const auto& param) { return std::string(param.param).substr(0, std::string(param.param).find('/')); });

TEST(GltfReader, TheSmithsonianDracoGlbReadsAsItsObj) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const auto folder = test::shared_data() / "meshes" / "smithsonian_usnm_1145291";
  TempDir dir;
  RecordingProgress progress;
  const Scan s = read_gltf(folder / "USNM_1145291-150k-2048-medium-100k-2048_draco.glb", {}, progress, dir.path() / "scratch");
  SilentProgress quiet;
  const Scan reference = read_obj(folder / "usnm_1145291.obj", {}, quiet);
  EXPECT_EQ(s.mesh.triangleCount(), 100000u);
  EXPECT_EQ(s.mesh.triangleCount(), reference.mesh.triangleCount());
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].width, 2048);
  // The GLB embeds the very JPEG the OBJ's material names.
  EXPECT_EQ(test::file_bytes(s.textures[0].path), test::file_bytes(folder / "usnm_1145291_diffuse.jpg"));
  ASSERT_EQ(s.materials.size(), 1u);
  ASSERT_EQ(s.mapImages.size(), 2u);  // its normal and occlusion maps
  EXPECT_GE(s.materials[0].normalTexture, 0);
  EXPECT_GE(s.materials[0].occlusionTexture, 0);
  EXPECT_NE(s.materials[0].normalTexture, s.materials[0].occlusionTexture);
  EXPECT_FLOAT_EQ(s.materials[0].metallicFactor, 0.1f);  // as the Smithsonian's material has them
  EXPECT_FLOAT_EQ(s.materials[0].roughnessFactor, 0.8f);
  // Draco quantized the positions; both sides within a small fraction of the diagonal.
  EXPECT_TRUE(every_vertex_matches(reference, s, 2e-4 * diagonal(reference), 2.0 / 4095));
}

}  // namespace
}  // namespace texmesh
