// The levels of detail as written: every real scan is converted and its files are read back the way a
// streaming client reads them; the properties the extension promises are checked on those bytes.
#include <draco/compression/decode.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "../../converter/test/test_files.h"
#include "texmesh/accessor_data.h"
#include "texmesh/convert.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/level_reader.h"
#include "texmesh/meshopt_copy.h"
#include "texmesh/obj_reader.h"

namespace texmesh {
namespace {

struct Bundle {
  tinygltf::Model model;
  StreamingExtension ext;
  std::vector<LevelGeometry> levels;
  Scan input;
};

// One (position, normal, uv) vertex as raw bytes, for byte-for-byte comparison.
std::string vertex_bytes(const std::vector<float>& p, const std::vector<float>& n, const std::vector<float>& t, std::size_t v) {
  std::string s(32, '\0');
  std::memcpy(s.data(), &p[3 * v], 12);
  std::memcpy(s.data() + 12, &n[3 * v], 12);
  if (!t.empty()) std::memcpy(s.data() + 24, &t[2 * v], 8);
  return s;
}

class LevelsOfScan : public testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!std::filesystem::is_directory(test::shared_data())) GTEST_SKIP() << "needs the shared test data at " << test::shared_data();
    ConvertOptions options;
    options.input = test::shared_data() / "meshes" / GetParam();
    options.outputDir = dir_.path() / "bundle";
    SilentProgress progress;
    const ConvertResult r = convert(options, progress);
    b_.model = load_gltf(r.coreFile);
    b_.ext = read_extension(b_.model);
    for (std::size_t k = 0; k < b_.ext.levels.size(); ++k) b_.levels.push_back(read_level_geometry(b_.model, b_.ext, k));
    b_.input = read_obj(options.input, {}, progress);
  }
  test::TempDir dir_;
  Bundle b_;
};

TEST_P(LevelsOfScan, FinestLevelHoldsTheInputVerticesByteForByte) {
  const LevelGeometry& finest = b_.levels.back();
  const TriangleMesh& in = b_.input.mesh;
  ASSERT_EQ(finest.vertexCount(), in.vertexCount());
  std::multiset<std::string> expected, actual;
  for (std::size_t v = 0; v < in.vertexCount(); ++v) expected.insert(vertex_bytes(in.positions, in.normals, in.texcoords, v));
  for (std::size_t v = 0; v < finest.vertexCount(); ++v) actual.insert(vertex_bytes(finest.positions, finest.normals, finest.texcoords, v));
  EXPECT_TRUE(expected == actual) << "a vertex moved, or its normal or texture coordinate changed";
}

TEST_P(LevelsOfScan, LevelsAreNestedPrefixesWithGrowingDetailAndShrinkingError) {
  const auto& levels = b_.ext.levels;
  ASSERT_GE(levels.size(), 2u);
  for (std::size_t k = 1; k < levels.size(); ++k) {
    EXPECT_GT(levels[k].vertexCount, levels[k - 1].vertexCount);
    EXPECT_GT(levels[k].triangleCount, levels[k - 1].triangleCount);
    EXPECT_LE(levels[k].error.max, levels[k - 1].error.max) << "errors do not decrease toward the finest level at " << k;
    EXPECT_LE(levels[k].error.rms, levels[k - 1].error.rms) << k;
    EXPECT_LE(levels[k].scale, levels[k - 1].scale);
    // A coarse level's vertices are the first vertices of every finer level, byte for byte.
    const LevelGeometry &c = b_.levels[k - 1], &f = b_.levels[k];
    EXPECT_EQ(0, std::memcmp(c.positions.data(), f.positions.data(), c.positions.size() * 4));
    EXPECT_EQ(0, std::memcmp(c.texcoords.data(), f.texcoords.data(), c.texcoords.size() * 4));
    // Its triangles use only that prefix (read_level_geometry refuses any index past it).
    std::uint32_t top = 0;
    for (const auto& p : c.primitives)
      for (std::uint32_t i : p.indices) top = std::max(top, i);
    EXPECT_LT(top, levels[k - 1].vertexCount);
  }
  EXPECT_EQ(levels.back().error.max, 0.0);
  EXPECT_EQ(levels.back().triangleCount, b_.input.mesh.triangleCount());
  EXPECT_EQ(levels.back().vertexCount, b_.input.mesh.vertexCount());
}

TEST_P(LevelsOfScan, CorePrimitiveIsTheFallbackLevelAndItsBytes) {
  const Level& shown = b_.ext.levels[std::size_t(b_.ext.fallbackLevel)];
  const LevelGeometry& g = b_.levels[std::size_t(b_.ext.fallbackLevel)];
  const auto& prims = b_.model.meshes.at(0).primitives;
  ASSERT_EQ(prims.size(), shown.primitives.size());
  for (std::size_t p = 0; p < prims.size(); ++p) {
    EXPECT_EQ(read_float_accessor(b_.model, prims[p].attributes.at("POSITION")), g.positions);
    EXPECT_EQ(read_float_accessor(b_.model, prims[p].attributes.at("TEXCOORD_0")), g.texcoords);
    EXPECT_EQ(read_index_accessor(b_.model, prims[p].indices), g.primitives[p].indices);
  }
  // The core buffer holds that level's vertices and indices and nothing else.
  std::size_t expected = std::size_t(shown.vertexCount) * (12 + 12 + 8);
  for (const auto& p : g.primitives) expected += ((p.indices.size() * (shown.vertexCount <= 0xFFFF ? 2 : 4)) + 3) & ~std::size_t(3);
  EXPECT_EQ(b_.model.buffers.at(0).data.size(), expected);
}

// Normals of the finest surface per position (area-weighted, welded), computed here independently.
std::map<std::array<float, 3>, std::array<double, 3>> surface_normals(const LevelGeometry& g) {
  std::map<std::array<float, 3>, std::array<double, 3>> n;
  auto pos = [&](std::uint32_t v) { return std::array<float, 3>{g.positions[3 * v], g.positions[3 * v + 1], g.positions[3 * v + 2]}; };
  for (const auto& p : g.primitives)
    for (std::size_t i = 0; i < p.indices.size(); i += 3) {
      const auto a = pos(p.indices[i]), b = pos(p.indices[i + 1]), c = pos(p.indices[i + 2]);
      const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
      const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
      const double x = e1[1] * e2[2] - e1[2] * e2[1], y = e1[2] * e2[0] - e1[0] * e2[2], z = e1[0] * e2[1] - e1[1] * e2[0];
      for (const auto& q : {a, b, c}) {
        auto& s = n[q];
        s[0] += x, s[1] += y, s[2] += z;
      }
    }
  return n;
}

TEST_P(LevelsOfScan, NoLevelFlipsAFaceOrFoldsTheUvLayout) {
  const LevelGeometry& finest = b_.levels.back();
  const auto normals = surface_normals(finest);
  // The UV orientations found around each vertex in the finest level.
  std::vector<std::uint8_t> orientations(finest.vertexCount(), 0);  // bit 0: positive seen, bit 1: negative seen
  std::set<std::array<std::uint32_t, 3>> original;
  auto uv_area = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const auto& t = finest.texcoords;
    return (double(t[2 * b]) - t[2 * a]) * (double(t[2 * c + 1]) - t[2 * a + 1]) - (double(t[2 * b + 1]) - t[2 * a + 1]) * (double(t[2 * c]) - t[2 * a]);
  };
  for (const auto& p : finest.primitives)
    for (std::size_t i = 0; i < p.indices.size(); i += 3) {
      std::array<std::uint32_t, 3> t{p.indices[i], p.indices[i + 1], p.indices[i + 2]};
      original.insert(t);
      const double a = uv_area(t[0], t[1], t[2]);
      for (std::uint32_t v : t) orientations[v] |= a > 0 ? 1 : (a < 0 ? 2 : 0);
    }
  for (std::size_t k = 0; k + 1 < b_.levels.size(); ++k) {
    std::size_t changed = 0;
    for (const auto& p : b_.levels[k].primitives)
      for (std::size_t i = 0; i < p.indices.size(); i += 3) {
        const std::array<std::uint32_t, 3> t{p.indices[i], p.indices[i + 1], p.indices[i + 2]};
        if (original.count(t)) continue;  // untouched triangles are the input's own
        ++changed;
        const float* a = &finest.positions[3 * t[0]];
        const float* b = &finest.positions[3 * t[1]];
        const float* c = &finest.positions[3 * t[2]];
        const double e1[3] = {double(b[0]) - a[0], double(b[1]) - a[1], double(b[2]) - a[2]};
        const double e2[3] = {double(c[0]) - a[0], double(c[1]) - a[1], double(c[2]) - a[2]};
        const double nx = e1[1] * e2[2] - e1[2] * e2[1], ny = e1[2] * e2[0] - e1[0] * e2[2], nz = e1[0] * e2[1] - e1[1] * e2[0];
        for (std::uint32_t v : t) {
          const auto& sn = normals.at({finest.positions[3 * v], finest.positions[3 * v + 1], finest.positions[3 * v + 2]});
          ASSERT_GT(nx * sn[0] + ny * sn[1] + nz * sn[2], 0) << "level " << k << " has a face turned away from the original surface";
        }
        // A folded UV triangle has an orientation no triangle around its corners had in the input.
        const double area = uv_area(t[0], t[1], t[2]);
        ASSERT_NE(area, 0.0) << "level " << k << " has a UV triangle without area";
        // Where the input's own layout is folded (a corner with triangles of both orientations) there is
        // nothing to judge by.
        if (orientations[t[0]] == 3 || orientations[t[1]] == 3 || orientations[t[2]] == 3) continue;
        for (std::uint32_t v : t) ASSERT_TRUE(orientations[v] & (area > 0 ? 1 : 2)) << "level " << k << " folds the UV layout at vertex " << v;
      }
    EXPECT_GT(changed, 0u) << "level " << k << " should have hole-filling triangles";
  }
}

INSTANTIATE_TEST_SUITE_P(Scans, LevelsOfScan,
                         testing::Values("spot/spot.obj", "ycb_banana/textured_simple_reoriented.obj", "danish_statue_maria/Maria.obj",
                                         "smithsonian_usnm_1145291/usnm_1145291.obj"),
                         [](const auto& param_info) {
                           std::string n = std::filesystem::path(param_info.param).stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace texmesh

// --- compressed forms ---

namespace texmesh {
namespace {

class CompressedLevels : public testing::Test {
 protected:
  tinygltf::Model convert_with(bool meshopt, bool draco) {
    ConvertOptions options;
    options.input = test::shared_data() / "meshes" / "danish_statue_maria" / "Maria.obj";
    options.outputDir = dir_.path() / (std::string(meshopt ? "m" : "") + (draco ? "d" : ""));
    options.meshopt = meshopt;
    options.draco = draco;
    SilentProgress progress;
    return load_gltf(convert(options, progress).coreFile);
  }
  test::TempDir dir_;
};

TEST_F(CompressedLevels, MeshoptDecodesToTheSameBytesInTheSameOrder) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const tinygltf::Model m = convert_with(true, false);
  std::size_t compressed_views = 0, packed = 0, plain = 0;
  for (std::size_t i = 0; i < m.bufferViews.size(); ++i) {
    const auto& view = m.bufferViews[i];
    const auto it = view.extensions.find("EXT_meshopt_compression");
    if (it == view.extensions.end()) continue;
    ++compressed_views;
    const auto& e = it->second;
    const auto& source = m.buffers.at(std::size_t(e.Get("buffer").GetNumberAsInt())).data;
    const auto offset = std::size_t(e.Get("byteOffset").GetNumberAsInt()), length = std::size_t(e.Get("byteLength").GetNumberAsInt());
    const auto stride = std::size_t(e.Get("byteStride").GetNumberAsInt()), count = std::size_t(e.Get("count").GetNumberAsInt());
    EXPECT_EQ(meshopt_copy_problem(m, i), "") << "view " << i;
    const auto fallback = buffer_view_bytes(m, int(i));
    EXPECT_EQ(count * stride, fallback.size()) << "view " << i;
    EXPECT_LE(offset + length, source.size());
    packed += length;
    plain += fallback.size();
  }
  EXPECT_GT(compressed_views, 10u);
  EXPECT_LT(packed, plain * 0.8) << "meshopt should save at least a fifth";
  // Normals are bytes in both forms; positions and texture coordinates stay exact floats.
  const StreamingExtension ext = read_extension(m);
  const auto& normal = m.accessors[std::size_t(ext.levels[0].vertices.at("NORMAL"))];
  EXPECT_EQ(normal.componentType, TINYGLTF_COMPONENT_TYPE_BYTE);
  EXPECT_TRUE(normal.normalized);
  EXPECT_EQ(m.accessors[std::size_t(ext.levels[0].vertices.at("POSITION"))].componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
}

TEST_F(CompressedLevels, DracoCoreIsTheFallbackLevelWithinItsQuantisation) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const tinygltf::Model m = convert_with(false, true);
  ASSERT_TRUE(std::count(m.extensionsRequired.begin(), m.extensionsRequired.end(), "KHR_draco_mesh_compression"));
  const StreamingExtension ext = read_extension(m);
  const LevelGeometry fallback = read_level_geometry(m, ext, std::size_t(ext.fallbackLevel));
  const auto& prim = m.meshes.at(0).primitives.at(0);
  const auto& draco_ext = prim.extensions.at("KHR_draco_mesh_compression");
  const auto bytes = buffer_view_bytes(m, draco_ext.Get("bufferView").GetNumberAsInt());
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  ASSERT_TRUE(decoded.ok());
  const draco::Mesh& dm = *decoded.value();
  EXPECT_EQ(dm.num_faces() * 3, fallback.primitives[0].indices.size());
  EXPECT_EQ(dm.num_points(), m.accessors.at(std::size_t(prim.attributes.at("POSITION"))).count);
  // Every decoded position is one of the level's, moved by at most the 14-bit quantisation step.
  const draco::PointAttribute* pos = dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t v = 0; v < fallback.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], fallback.positions[3 * v + std::size_t(k)]), hi[k] = std::max(hi[k], fallback.positions[3 * v + std::size_t(k)]);
  const float step = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / float((1 << 14) - 1);
  std::size_t same_order = 0;
  for (draco::PointIndex p(0); p < dm.num_points(); ++p) {
    float q[3];
    pos->GetMappedValue(p, q);
    float best = 1e30f;
    for (std::size_t v = 0; v < fallback.vertexCount(); ++v) {
      float d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::fabs(q[k] - fallback.positions[3 * v + std::size_t(k)]));
      best = std::min(best, d);
    }
    ASSERT_LE(best, step) << "decoded point " << p.value();
    if (p.value() >= fallback.vertexCount()) continue;  // a point Draco added
    float d0 = 0;
    for (int k = 0; k < 3; ++k) d0 = std::max(d0, std::fabs(q[k] - fallback.positions[3 * std::size_t(p.value()) + std::size_t(k)]));
    same_order += d0 <= step;
  }
  // Draco reorders the points (which is why level data never uses it): record how much survived.
  RecordProperty("draco_points_in_original_order", int(same_order));
  EXPECT_LT(same_order, dm.num_points()) << "Draco kept the order here; the spec still does not rely on it";
}

}  // namespace
}  // namespace texmesh

namespace texmesh {
namespace {

// Small random height fields: noisy surfaces where sampled errors vary most from level to level. Each
// converts (convert checks its output against every rule of the spec, so a bundle breaking one, such as
// a finer level reporting more error than a coarser one, fails the run) with monotone errors.
TEST(RandomSurfaces, HeightFieldsConvertToBundlesWithMonotoneErrors) {
  test::TempDir dir;
  std::uint32_t state = 12345;
  auto uniform = [&] {
    state = state * 1664525u + 1013904223u;
    return double(state >> 8) / double(1u << 24);
  };
  for (int run = 0; run < 40; ++run) {
    const int n = 8 + run % 17;
    std::string obj;
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x <= n; ++x) obj += "v " + std::to_string(double(x) / n) + " " + std::to_string(double(y) / n) + " " + std::to_string(0.2 * uniform()) + "\n";
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const int a = y * (n + 1) + x + 1, b = a + 1, c = a + n + 1, d = c + 1;
        obj += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + "\nf " + std::to_string(a) + " " +
               std::to_string(d) + " " + std::to_string(c) + "\n";
      }
    ConvertOptions o;
    o.input = dir.write("grid" + std::to_string(run) + ".obj", obj);
    o.outputDir = dir.path() / ("out" + std::to_string(run));
    SilentProgress quiet;
    ConvertResult r;
    ASSERT_NO_THROW(r = convert(o, quiet)) << "run " << run << ", a " << n << "x" << n << " grid";
    const StreamingExtension ext = read_extension(load_gltf(r.coreFile));
    for (std::size_t l = 1; l < ext.levels.size(); ++l) {
      EXPECT_LE(ext.levels[l].error.max, ext.levels[l - 1].error.max) << "run " << run << ", level " << l;
      EXPECT_LE(ext.levels[l].error.rms, ext.levels[l - 1].error.rms) << "run " << run << ", level " << l;
    }
  }
}

}  // namespace
}  // namespace texmesh
