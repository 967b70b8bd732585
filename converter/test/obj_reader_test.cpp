#include "texmesh/obj_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "test_files.h"
#include "texmesh/image_io.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

using test::RecordingProgress;
using test::TempDir;


Scan read(const std::filesystem::path& p, ScanReadOptions options = {}) {
  SilentProgress progress;
  return read_obj(p, options, progress);
}

std::string error_of(const std::filesystem::path& p, ScanReadOptions options = {}) {
  try {
    read(p, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";

// --- The peer corpus: every file converts as expected, or fails with its file, line and problem. ---

struct CorpusCase {
  const char* file;
  std::size_t triangles;  // 0: must fail
  const char* error;      // expected message after the path, when failing
};

void PrintTo(const CorpusCase& c, std::ostream* os) { *os << c.file; }

class EdgeCaseCorpus : public testing::TestWithParam<CorpusCase> {};

TEST_P(EdgeCaseCorpus, ConvertsOrFailsCleanly) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const CorpusCase& c = GetParam();
  const auto path = test::shared_data() / "obj-edge-cases" / c.file;
  if (c.triangles == 0) {
    const std::string message = error_of(path);
    EXPECT_EQ(message, path.string() + c.error);
    EXPECT_EQ(message.find('\n'), std::string::npos) << "errors are one line";
    return;
  }
  const Scan scan = read(path);
  EXPECT_EQ(scan.mesh.triangleCount(), c.triangles);
  for (const Primitive& p : scan.mesh.primitives)
    for (std::uint32_t i : p.indices) ASSERT_LT(i, scan.mesh.vertexCount());
  for (float n : scan.mesh.normals) ASSERT_TRUE(std::isfinite(n));
}

INSTANTIATE_TEST_SUITE_P(
    AssimpObjCorpus, EdgeCaseCorpus,
    testing::Values(CorpusCase{"WusonOBJ.obj", 3732, ""}, CorpusCase{"box.obj", 12, ""}, CorpusCase{"box_UTF16BE.obj", 12, ""},
                    CorpusCase{"box_longline.obj", 12, ""}, CorpusCase{"box_mat_with_spaces.obj", 12, ""},
                    CorpusCase{"box_without_lineending.obj", 12, ""}, CorpusCase{"concave_polygon.obj", 64, ""},
                    CorpusCase{"cube_mtllib_after_g.obj", 0,
                               ":2: material library 'cube_mtllib_after_g.mat' not found (set read.allowMissingTexture to use flat materials)"},
                    CorpusCase{"cube_usemtl.obj", 12, ""}, CorpusCase{"cube_with_vertexcolors.obj", 12, ""},
                    CorpusCase{"cube_with_vertexcolors_uni.obj", 12, ""}, CorpusCase{"empty_mat.obj", 256, ""},
                    CorpusCase{"multiple_spaces.obj", 1, ""}, CorpusCase{"number_formats.obj", 0, ":11: malformed number '3.1+e2'"},
                    CorpusCase{"point_cloud.obj", 0, ": no faces to convert (3 vertices; points and lines are not supported)"},
                    CorpusCase{"regr01.obj", 2710, ""}, CorpusCase{"regr_3429812.obj", 4, ""},
                    CorpusCase{"space_in_material_name.obj", 64, ""}, CorpusCase{"spider.obj", 1368, ""},
                    CorpusCase{"testline.obj", 0, ": no faces to convert (8 vertices, 6 line elements; points and lines are not supported)"},
                    CorpusCase{"testmixed.obj", 12, ""},
                    CorpusCase{"testpoints.obj", 0, ": no faces to convert (8 vertices, 6 point elements; points and lines are not supported)"}),
    [](const auto& param_info) {
      std::string n = param_info.param.file;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(EdgeCases, EveryCorpusFileIsCovered) {
  TEXMESH_REQUIRE_SHARED_DATA();
  std::size_t objs = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::shared_data() / "obj-edge-cases")) objs += e.path().extension() == ".obj";
  EXPECT_EQ(objs, 22u) << "a new corpus file needs its expected outcome above";
}

TEST(EdgeCases, MaterialNamesWithSpacesResolve) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const Scan a = read(test::shared_data() / "obj-edge-cases" / "box_mat_with_spaces.obj");
  ASSERT_EQ(a.materials.size(), 1u);
  EXPECT_EQ(a.materials[0].name, "Material name with many, many spaces");
  EXPECT_FLOAT_EQ(a.materials[0].baseColorFactor[0], 0.2f);
  const Scan b = read(test::shared_data() / "obj-edge-cases" / "space_in_material_name.obj");
  EXPECT_EQ(b.materials[0].name, "Hard Shiny Plastic White");
  EXPECT_NEAR(b.materials[0].baseColorFactor[2], 0.411765f, 1e-6);
}

TEST(EdgeCases, SpiderKeepsItsMaterialsAndWindowsPathTextures) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const Scan s = read(test::shared_data() / "obj-edge-cases" / "spider.obj");
  EXPECT_EQ(s.materials.size(), 4u);
  EXPECT_EQ(s.textures.size(), 4u);
  for (const Material& m : s.materials) EXPECT_GE(m.baseColorTexture, 0) << m.name;
  EXPECT_FALSE(s.mesh.texcoords.empty());
}

// The 66-gon's area by the shoelace formula over its corners as the file lists them (all in x = -1.146).
double concave_polygon_area(const std::filesystem::path& obj) {
  std::ifstream in(obj);
  std::vector<std::pair<double, double>> v;
  std::vector<std::size_t> face;
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "v") {
      double x, y, z;
      s >> x >> y >> z;
      v.push_back({y, z});
    } else if (key == "f") {
      for (std::string corner; s >> corner;) face.push_back(std::stoul(corner.substr(0, corner.find('/'))) - 1);
    }
  }
  double a = 0;
  for (std::size_t i = 0; i < face.size(); ++i) {
    const auto& p = v[face[i]];
    const auto& q = v[face[(i + 1) % face.size()]];
    a += p.first * q.second - q.first * p.second;
  }
  return std::fabs(a) / 2;
}

TEST(EdgeCases, ConcavePolygonKeepsItsArea) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const auto obj = test::shared_data() / "obj-edge-cases" / "concave_polygon.obj";
  const Scan s = read(obj);
  // The triangles must cover the polygon exactly once: same orientation, areas summing to the polygon's.
  double signed_sum = 0, abs_sum = 0;
  const auto& p = s.mesh.positions;
  for (const Primitive& prim : s.mesh.primitives)
    for (std::size_t t = 0; t < prim.indices.size(); t += 3) {
      const std::size_t a = prim.indices[t], b = prim.indices[t + 1], c = prim.indices[t + 2];
      const double area = ((p[3 * b + 1] - p[3 * a + 1]) * (p[3 * c + 2] - p[3 * a + 2]) -
                           (p[3 * b + 2] - p[3 * a + 2]) * (p[3 * c + 1] - p[3 * a + 1])) / 2;
      signed_sum += area;
      abs_sum += std::fabs(area);
    }
  EXPECT_NEAR(std::fabs(signed_sum), abs_sum, 1e-9) << "some triangle is flipped: the polygon was not triangulated inside";
  EXPECT_NEAR(abs_sum, concave_polygon_area(obj), 1e-5);
}

TEST(EdgeCases, MissingLibraryAllowedBecomesFlat) {
  TEXMESH_REQUIRE_SHARED_DATA();
  ScanReadOptions allow;
  allow.allowMissingTexture = true;
  RecordingProgress progress;
  const Scan s = read_obj(test::shared_data() / "obj-edge-cases" / "cube_mtllib_after_g.obj", allow, progress);
  EXPECT_EQ(s.mesh.triangleCount(), 12u);
  EXPECT_TRUE(progress.said("material library 'cube_mtllib_after_g.mat' not found"));
}

TEST(EdgeCases, VertexColoursSurvive) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const Scan s = read(test::shared_data() / "obj-edge-cases" / "cube_with_vertexcolors.obj");
  ASSERT_EQ(s.mesh.colors.size(), s.mesh.vertexCount() * 3);
}

// --- Paths, textures, limits ---

TEST(ObjReader, TextureAndLibraryResolveRelativeToTheirFiles) {
  TempDir dir;
  Pixels px{4, 4, 3, std::vector<std::uint8_t>(48, 200)};
  std::filesystem::create_directories(dir.path() / "mat" / "tex");
  write_png(dir.path() / "mat" / "tex" / "t.png", px);
  dir.write("mat/m.mtl", "newmtl m\nmap_Kd tex/t.png\n");
  const auto obj = dir.write("s.obj", "mtllib mat/m.mtl\nusemtl m\n" + kTriangle + "f 1/1 2/2 3/3\n");
  const Scan s = read(obj);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.textures[0].width, 4);
  EXPECT_EQ(s.materials[0].baseColorTexture, 0);
}

TEST(ObjReader, PathsOutsideTheInputFolderAreRefusedUnlessAllowed) {
  TempDir dir;
  dir.write("lib.mtl", "newmtl m\nKd 1 0 0\n");
  const auto obj = dir.write("in/s.obj", "mtllib ../lib.mtl\nusemtl m\n" + kTriangle + "f 1 2 3\n");
  EXPECT_EQ(error_of(obj), obj.string() + ":1: material library '../lib.mtl' is outside the input's folder " +
                               std::filesystem::weakly_canonical(dir.path() / "in").string() + " (set read.allowOutsidePaths to allow it)");
  ScanReadOptions allow;
  allow.allowOutsidePaths = true;
  EXPECT_FLOAT_EQ(read(obj, allow).materials[0].baseColorFactor[1], 0.0f);

  dir.write("in/m2.mtl", "newmtl m\nmap_Kd /etc/passwd\n");
  const auto obj2 = dir.write("in/t.obj", "mtllib m2.mtl\nusemtl m\n" + kTriangle + "f 1 2 3\n");
  EXPECT_NE(error_of(obj2).find("m2.mtl:2: texture '/etc/passwd' is outside the input's folder"), std::string::npos);
}

TEST(ObjReader, MissingTextureIsAnErrorUnlessAllowed) {
  TempDir dir;
  dir.write("m.mtl", "newmtl m\nKd 0 0 1\nmap_Kd gone.jpg\n");
  const auto obj = dir.write("s.obj", "mtllib m.mtl\nusemtl m\n" + kTriangle + "f 1/1 2/2 3/3\n");
  EXPECT_EQ(error_of(obj), (dir.path() / "m.mtl").string() +
                               ":3: texture 'gone.jpg' not found (set read.allowMissingTexture to use a flat material)");
  ScanReadOptions allow;
  allow.allowMissingTexture = true;
  RecordingProgress progress;
  const Scan s = read_obj(obj, allow, progress);
  EXPECT_EQ(s.materials[0].baseColorTexture, -1);
  EXPECT_FLOAT_EQ(s.materials[0].baseColorFactor[2], 1.0f);  // the flat material keeps Kd
  EXPECT_TRUE(progress.said("becomes flat"));
}

TEST(ObjReader, UnreadableTextureIsAnError) {
  TempDir dir;
  dir.write("bad.png", "this is not a png at all");
  dir.write("m.mtl", "newmtl m\nmap_Kd bad.png\n");
  const auto obj = dir.write("s.obj", "mtllib m.mtl\nusemtl m\n" + kTriangle + "f 1/1 2/2 3/3\n");
  const std::string e = error_of(obj);
  EXPECT_EQ(e.rfind((dir.path() / "bad.png").string() + ": cannot read image", 0), 0u) << e;
}

TEST(ObjReader, HugeImageHeaderIsRefusedBeforeReadingPixels) {
  TempDir dir;
  // A valid PNG signature and IHDR claiming 100000 x 100000 RGB pixels, and nothing else.
  std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x02\0\0\0\0\0\0\0", 33);
  const auto p = dir.write("huge.png", png);
  try {
    probe_image(p, "m.mtl", 3);
    FAIL() << "accepted a 10-gigapixel header";
  } catch (const InputError& e) {
    // Refused from the header and the file's size, before any reader meets the missing bytes.
    EXPECT_NE(std::string(e.what()).find("image claims 100000x100000 pixels in 33 bytes"), std::string::npos) << e.what();
  }
  // A whole file beyond the limits is refused by them, still before any pixel is read.
  write_png(dir.path() / "big.png", Pixels{64, 64, 3, std::vector<std::uint8_t>(64 * 64 * 3, 7)});
  try {
    probe_image(dir.path() / "big.png", "m.mtl", 3, ImageLimits{32, 1024});
    FAIL() << "accepted a 64x64 image under a 32-texel side limit";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit of 32 per side"), std::string::npos) << e.what();
  }
}

TEST(ObjReader, FileWithoutFacesOrMissing) {
  TempDir dir;
  EXPECT_EQ(error_of(dir.path() / "none.obj"), (dir.path() / "none.obj").string() + ": file not found");
  const auto obj = dir.write("v.obj", "v 0 0 0\n");
  EXPECT_EQ(error_of(obj), obj.string() + ": no faces to convert (1 vertices; points and lines are not supported)");
  const auto degenerate = dir.write("d.obj", "v 0 0 0\nv 1 0 0\nf 1 2 2\n");
  EXPECT_EQ(error_of(degenerate), degenerate.string() + ": every face is degenerate (repeats a vertex); nothing to convert");
  ScanReadOptions small;
  small.maxFileBytes = 5;
  EXPECT_EQ(error_of(obj, small), obj.string() + ": file is 8 bytes, more than the limit of 5");
}

TEST(ObjReader, UndefinedMaterialIsFlatGreyWithANotice) {
  TempDir dir;
  dir.write("m.mtl", "newmtl a\nKd 1 1 1\n");
  const auto obj = dir.write("s.obj", "mtllib m.mtl\nusemtl b\n" + kTriangle + "f 1 2 3\n");
  RecordingProgress progress;
  const Scan s = read_obj(obj, {}, progress);
  EXPECT_EQ(s.materials[0].name, "b");
  EXPECT_TRUE(progress.said("material 'b' is not defined"));
}

// Counts the steps begun, and throws Cancelled at the first advance once `cancelAfterAdvances` have passed
// (what TerminalProgress does after Ctrl-C).
class StepCountingProgress final : public Progress {
 public:
  void begin(std::string_view step, std::uint64_t) override { steps.emplace_back(step); }
  void advance(std::uint64_t) override {
    if (++advances > cancelAfterAdvances) throw Cancelled();
  }
  void end() override {}
  void notice(std::string_view) override {}
  std::size_t count(const std::string& step) const { return static_cast<std::size_t>(std::count(steps.begin(), steps.end(), step)); }
  std::vector<std::string> steps;
  std::uint64_t advances = 0;
  std::uint64_t cancelAfterAdvances = ~std::uint64_t{0};
};

TEST(ObjReader, ALibraryNamedManyTimesIsReadOnce) {
  TempDir dir;
  dir.write("m.mtl", "newmtl m\nKd 1 0 0\n");
  dir.write("sub/other.mtl", "newmtl m\nKd 0 1 0\n");
  std::string obj_text;
  for (int i = 0; i < 200; ++i) obj_text += i % 2 ? "mtllib ./m.mtl\n" : "mtllib m.mtl\n";
  obj_text += "mtllib sub/../m.mtl sub/other.mtl\nusemtl m\n" + kTriangle + "f 1 2 3\n";
  const auto obj = dir.write("s.obj", obj_text);
  StepCountingProgress progress;
  const Scan s = read_obj(obj, {}, progress);
  EXPECT_EQ(progress.count("parsing m.mtl"), 1u) << "the same file under three spellings is one library";
  EXPECT_EQ(progress.count("parsing other.mtl"), 1u);
  EXPECT_FLOAT_EQ(s.materials[0].baseColorFactor[0], 1.0f) << "the first definition of a material still wins";
}

TEST(ObjReader, CancellingStopsInsideALongParse) {
  TempDir dir;
  std::string big;
  for (int i = 0; i < 200000; ++i) big += "v 0.123456 0.654321 0.111111\n";  // about 6 MB
  big += "f 1 2 3\n";
  const auto obj = dir.write("big.obj", big);
  StepCountingProgress progress;
  progress.cancelAfterAdvances = 1;
  EXPECT_THROW(read_obj(obj, {}, progress), Cancelled);
  EXPECT_EQ(progress.steps.back(), "parsing") << "stopped while parsing the OBJ, not after it";
  EXPECT_EQ(progress.advances, 2u) << "progress is reported per MiB, so a cancel lands within one";

  std::string mtl = "newmtl m\n";
  for (int i = 0; i < 200000; ++i) mtl += "Ka 0.123456 0.654321 0.111111\n";  // about 6 MB
  dir.write("m.mtl", mtl);
  const auto small = dir.write("s.obj", "mtllib m.mtl\n" + kTriangle + "f 1 2 3\n");
  StepCountingProgress mtl_progress;
  mtl_progress.cancelAfterAdvances = 2;
  EXPECT_THROW(read_obj(small, {}, mtl_progress), Cancelled);
  EXPECT_EQ(mtl_progress.steps.back(), "parsing m.mtl");
}

// --- Real scans ---

TEST(RealScans, EveryScanReadsWithItsTexture) {
  TEXMESH_REQUIRE_SHARED_DATA();
  struct Expect {
    const char* obj;
    std::size_t triangles;
    int texture_width;
  };
  for (const Expect& e : {Expect{"spot/spot.obj", 5856, 1024}, Expect{"ycb_banana/textured_simple_reoriented.obj", 15728, 4096},
                          Expect{"danish_statue_maria/Maria.obj", 20662, 2048},
                          Expect{"smithsonian_usnm_1145291/usnm_1145291.obj", 100000, 2048}}) {
    const Scan s = read(test::shared_data() / "meshes" / e.obj);
    EXPECT_EQ(s.mesh.triangleCount(), e.triangles) << e.obj;
    ASSERT_EQ(s.textures.size(), 1u) << e.obj;
    EXPECT_EQ(s.textures[0].width, e.texture_width) << e.obj;
    EXPECT_EQ(s.mesh.texcoords.size(), s.mesh.vertexCount() * 2) << e.obj;
  }
}

}  // namespace
}  // namespace texmesh
