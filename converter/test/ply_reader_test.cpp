#include "texmesh/ply_reader.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <map>

#include "ply_parser.h"
#include "scan_compare.h"
#include "test_files.h"
#include "texmesh/image_io.h"
#include "texmesh/obj_reader.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

using test::RecordingProgress;
using test::TempDir;

// Binary PLY bodies by hand, in either byte order.
class BinaryBody {
 public:
  explicit BinaryBody(bool big) : big_(big) {}
  template <typename T>
  BinaryBody& put(T value) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big_) std::reverse(b, b + sizeof(T));
    bytes_.append(reinterpret_cast<const char*>(b), sizeof(T));
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_;
  std::string bytes_;
};

void write_texture(const TempDir& dir, const std::string& name) { write_png(dir.path() / name, Pixels{4, 4, 3, std::vector<std::uint8_t>(48, 200)}); }

std::string error_of(const std::filesystem::path& p, ScanReadOptions options = {}) {
  RecordingProgress progress;
  try {
    read_ply(p, options, progress);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kAsciiQuad =
    "ply\nformat ascii 1.0\ncomment TextureFile tex.png\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property float s\nproperty float t\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n"
    "property list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    "0 0 0 0 0 255 0 0\n1 0 0 1 0 0 255 0\n1 1 0 1 1 0 0 255\n0 1 0 0 1 255 255 255\n4 0 1 2 3\n2 0 1\n0 1\n";

TEST(PlyReader, AsciiWithPerVertexUvsColoursAndAQuad) {
  TempDir dir;
  write_texture(dir, "tex.png");
  RecordingProgress progress;
  const Scan s = read_ply(dir.write("quad.ply", kAsciiQuad), {}, progress);
  EXPECT_EQ(s.mesh.triangleCount(), 2u);  // the quad, triangulated; the two-corner face left out
  EXPECT_EQ(s.mesh.vertexCount(), 4u);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].path.filename(), "tex.png");
  ASSERT_EQ(s.mesh.colors.size(), 12u);
  ASSERT_EQ(s.mesh.texcoords.size(), 8u);
  // UVs come out in glTF's orientation: the PLY's t = 0 corner (0,0,0) at v = 1.
  for (std::uint32_t v = 0; v < 4; ++v)
    if (s.mesh.positions[3 * v] == 0 && s.mesh.positions[3 * v + 1] == 0) {
      EXPECT_FLOAT_EQ(s.mesh.texcoords[2 * v + 1], 1.0f);
      EXPECT_FLOAT_EQ(s.mesh.colors[3 * v], 1.0f);
      EXPECT_FLOAT_EQ(s.mesh.colors[3 * v + 1], 0.0f);
    }
  EXPECT_TRUE(progress.said("ignored 1 face(s) with fewer than 3 corners"));
  EXPECT_TRUE(progress.said("read past 1 element type(s)"));
  EXPECT_TRUE(progress.said("no normals; computed smooth normals"));
}

TEST(PlyReader, BinaryEitherOrderWithPerCornerUvsAndTwoTextures) {
  for (const bool big : {false, true}) {
    TempDir dir;
    write_texture(dir, "a.png");
    write_texture(dir, "b b.png");  // a name with a space: the rest of the comment line
    std::string header = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                         " 1.0\ncomment TextureFile a.png\ncomment TextureFile b b.png\nelement vertex 4\nproperty double x\nproperty double y\n"
                         "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 2\n"
                         "property list uchar uint vertex_indices\nproperty list uchar float texcoord\nproperty int texnumber\nend_header\n";
    BinaryBody body(big);
    const double p[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (const auto& q : p) body.put(q[0]).put(q[1]).put(0.0).put(0.0f).put(0.0f).put(1.0f);
    body.put(std::uint8_t(3)).put(0u).put(1u).put(2u).put(std::uint8_t(6)).put(0.0f).put(0.0f).put(0.5f).put(0.0f).put(0.5f).put(0.5f).put(std::int32_t(0));
    body.put(std::uint8_t(3)).put(0u).put(2u).put(3u).put(std::uint8_t(6)).put(0.5f).put(0.5f).put(1.0f).put(0.5f).put(1.0f).put(1.0f).put(std::int32_t(1));
    RecordingProgress progress;
    const Scan s = read_ply(dir.write("two.ply", header + body.bytes()), {}, progress);
    EXPECT_EQ(s.mesh.triangleCount(), 2u) << big;
    ASSERT_EQ(s.textures.size(), 2u) << big;
    ASSERT_EQ(s.materials.size(), 2u) << big;
    ASSERT_EQ(s.mesh.primitives.size(), 2u) << big;
    EXPECT_EQ(s.textures[std::size_t(s.materials[1].baseColorTexture)].path.filename(), "b b.png");
    // Vertices 0 and 2 carry other UVs in each face: split there, 6 in all.
    EXPECT_EQ(s.mesh.vertexCount(), 6u) << big;
    EXPECT_FLOAT_EQ(s.mesh.normals[2], 1.0f);
  }
}

TEST(PlyReader, BadFilesFailWithOneLineNamingTheFile) {
  TempDir dir;
  write_texture(dir, "tex.png");
  int written = 0;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = kAsciiQuad;
    text.replace(text.find(from), from.size(), to);
    return dir.write("bad" + std::to_string(++written) + ".ply", text);
  };
  const std::vector<std::pair<std::filesystem::path, std::string>> cases{
      {dir.write("bad.ply", "plx\n"), "not a PLY file"},
      {with("format ascii 1.0", "format binary_middle_endian 1.0"), "unknown format 'binary_middle_endian'"},
      {with("4 0 1 2 3", "4 0 1 2 4"), "vertex index 4 is outside the 4 vertices"},
      {with("element vertex 4", "element vertex 4000000000"), "declares 4000000000 entries, more than the file's"},
      {with("0 1\n", ""), "the file ends inside the data"},
      {with("1 1 0 1 1 0 0 255", "1 1 0 1 1 0 0 256"), "is outside its declared type"},
      {with("0 1 0 0 1 255 255 255", "0 1 nan 0 1 255 255 255"), "is not a finite number"},
      {with("comment TextureFile tex.png", "comment TextureFile missing.png"), "texture 'missing.png' not found"},
      {with("comment TextureFile tex.png", "comment TextureFile ../tex.png"), "is outside the input's folder"},
  };
  for (const auto& [file, why] : cases) {
    const std::string e = error_of(file);
    EXPECT_NE(e.find(why), std::string::npos) << e;
    EXPECT_EQ(e.rfind(file.string(), 0), 0u) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  ScanReadOptions lenient;
  lenient.allowMissingTexture = true;
  RecordingProgress progress;
  const Scan flat = read_ply(with("comment TextureFile tex.png", "comment TextureFile missing.png"), lenient, progress);
  EXPECT_TRUE(flat.textures.empty());
  EXPECT_TRUE(progress.said("becomes flat"));
  // A texture number past the named textures.
  std::string header = "ply\nformat ascii 1.0\ncomment TextureFile tex.png\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\nproperty int texnumber\nend_header\n";
  EXPECT_NE(error_of(dir.write("tn.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 0 0 1 3\n")).find("texnumber 3 names no texture"), std::string::npos);
  EXPECT_NE(error_of(dir.write("tc.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 4 0 0 1 0 0\n")).find("texcoord list holds 4 values for its 3 corners"),
            std::string::npos);
  EXPECT_NE(error_of(dir.write("pc.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n"))
                .find("point clouds are not supported"),
            std::string::npos);
}

// --- Scans as another tool writes PLY: assimp's ASCII and binary exports of the shared OBJ scans. ---

class ExportedByAssimp : public testing::TestWithParam<const char*> {};

TEST_P(ExportedByAssimp, ReadsAsTheObjItCameFrom) {
  TEXMESH_REQUIRE_SHARED_DATA();
  if (std::system("assimp version >/dev/null 2>&1") != 0) GTEST_SKIP() << "assimp is not installed (scripts/install-deps.sh installs assimp-utils)";
  const std::filesystem::path obj = test::shared_data() / "meshes" / GetParam();
  SilentProgress quiet;
  const Scan reference = read_obj(obj, {}, quiet);
  for (const std::string format : {"ply", "plyb"}) {
    TempDir dir;
    const auto out = dir.path() / "exported.ply";
    const std::string command = "assimp export '" + obj.string() + "' '" + out.string() + "' -f" + format + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    // assimp names the texture by its file name, beside the PLY, and leaves copying it to the user.
    for (const TextureImage& t : reference.textures) std::filesystem::copy_file(t.path, dir.path() / t.path.filename());
    RecordingProgress progress;
    const Scan s = read_ply(out, {}, progress);
    EXPECT_EQ(s.mesh.triangleCount(), reference.mesh.triangleCount()) << format;
    EXPECT_EQ(s.mesh.vertexCount(), reference.mesh.vertexCount()) << format;
    ASSERT_EQ(s.textures.size(), reference.textures.size()) << format;
    // assimp parses numbers with its own fast_atof (a few positions 1 ulp off the correctly rounded float).
    EXPECT_TRUE(test::every_vertex_matches(reference, s, 1e-6 * test::diagonal(reference), 1e-6)) << format;
    EXPECT_TRUE(test::every_vertex_matches(s, reference, 1e-6 * test::diagonal(reference), 1e-6)) << format;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedScans, ExportedByAssimp, testing::Values("spot/spot.obj", "ycb_banana/textured_simple_reoriented.obj"),
                         [](const auto& param) { return std::string(param.param).substr(0, std::string(param.param).find('/')); });

}  // namespace
}  // namespace texmesh
