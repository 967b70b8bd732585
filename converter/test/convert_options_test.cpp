#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <functional>

#include "mesh_fixtures.h"
#include "test_files.h"
#include "texmesh/bundle_validation.h"
#include "texmesh/image_io.h"
#include "texmesh/convert.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

ConvertOptions valid() {
  ConvertOptions o;
  o.input = "scan.obj";
  o.outputDir = "bundle";
  return o;
}

std::string field_refused(const std::function<void(ConvertOptions&)>& change) {
  ConvertOptions o = valid();
  change(o);
  try {
    check_convert_options(o);
  } catch (const OptionError& e) {
    return e.field();
  }
  return "";
}

TEST(ConvertOptions, EachFieldOutOfRangeIsNamed) {
  EXPECT_EQ(field_refused([](ConvertOptions&) {}), "");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.quality = 30; }), "tiles.quality");  // below the default range 40..100
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.qualityLow = 42; }), "tiles.qualityRange");  // not on the ladder
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.ladder = {10, 50, 40, 100}; }), "tiles.ladder");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.ladder = {10, 50, 100, 101}; }), "tiles.ladder");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.ladder = {10, 50, 100}; }), "tiles.qualityRange");  // 40 not on it
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.grid.tileSize = 100; }), "tiles.grid.tileSize");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.grid = {17, 4, 0}; }), "tiles.grid");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.grid = {16, 16, 0}; }), "");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.fallbackSize = 8; }), "tiles.fallbackSize");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.mapSize = 8; }), "tiles.mapSize");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.mapSize = 0; }), "");  // no maps
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.tiles.separateFiles = o.tiles.packs = false; }), "tiles.separateFiles");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.lod.targets = {0.25, 0.5}; }), "lod.targets");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.lod.targets = {1.5}; }), "lod.targets");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.lod.maxError = 0; }), "lod.maxError");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.lod.sigmas = {0.2, 0.1}; }), "lod.sigmas");
  EXPECT_EQ(field_refused([](ConvertOptions& o) { o.fallbackLevel = -1; }), "fallbackLevel");
}

TEST(ConvertOptions, ABadOptionCostsNoWorkAndLeavesNoOutput) {
  test::TempDir dir;
  ConvertOptions o = valid();
  o.input = dir.path() / "missing.obj";  // would be an InputError, were the options read after it
  o.outputDir = dir.path() / "bundle";
  o.tiles.quality = 30;
  SilentProgress quiet;
  try {
    convert(o, quiet);
    FAIL() << "convert accepted quality 30 outside 40..100";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "tiles.quality");
    EXPECT_EQ(std::string(e.what()), "tiles.quality: 30 is outside the quality range 40..100");
  }
  EXPECT_FALSE(std::filesystem::exists(o.outputDir));
}

TEST(ConvertScan, AScanInMemoryBecomesAValidBundleAndABrokenOneIsRefused) {
  test::TempDir dir;
  Scan scan;
  scan.name = "field";
  scan.mesh = test::height_grid(24, [](double x, double y) { return 0.1 * std::sin(6 * x) * std::cos(5 * y); });
  write_png(dir.path() / "skin.png", Pixels{64, 64, 3, std::vector<std::uint8_t>(64 * 64 * 3, 90)});
  scan.textures.push_back(probe_image(dir.path() / "skin.png", "test", 0));
  scan.materials.push_back({"skin", {1, 1, 1, 1}, 0});
  ConvertOptions o;
  o.outputDir = dir.path() / "bundle";
  SilentProgress quiet;
  const ConvertResult r = convert_scan(scan, o, quiet);
  EXPECT_EQ(r.triangles, 2u * 24 * 24);
  EXPECT_GT(r.levels, 1u);
  EXPECT_TRUE(validate_bundle(r.coreFile, {true, {}}).violations.empty());

  Scan broken = scan;
  broken.mesh.primitives[0].indices[5] = 100000;
  o.outputDir = dir.path() / "broken";
  try {
    convert_scan(broken, o, quiet);
    FAIL() << "an index past the vertices was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uses vertex 100000 of 625"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(o.outputDir));
}

}  // namespace
}  // namespace texmesh
