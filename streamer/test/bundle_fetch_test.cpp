#include "bundle_fetch.h"

#include <gtest/gtest.h>

namespace texmesh {
namespace {

// A core of two levels over buffers 1-4 (one block and one index buffer per level), each view with an
// EXT_meshopt_compression copy in buffers 5-8 a quarter of the size.
CoreDocument two_level_core() {
  CoreDocument core;
  core.bufferUris = {"core.bin", "lod0.v.bin", "lod0.i.bin", "lod1.v.bin", "lod1.i.bin", "lod0.v.meshopt.bin", "lod0.i.meshopt.bin",
                     "lod1.v.meshopt.bin", "lod1.i.meshopt.bin"};
  core.bufferLengths = {100, 4000, 4000, 8000, 8000, 1000, 1000, 2000, 2000};
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  for (int b = 1; b <= 4; ++b) {
    views.push_back({{"buffer", b}, {"extensions", {{"EXT_meshopt_compression", {{"buffer", b + 4}}}}}});
    accessors.push_back({{"bufferView", b - 1}});
  }
  core.doc = {{"bufferViews", views}, {"accessors", accessors}};
  for (int k = 0; k < 2; ++k) {
    Level level;
    level.vertices["POSITION"] = 2 * k;
    level.primitives.push_back({0, 2 * k + 1});
    core.ext.levels.push_back(level);
  }
  return core;
}

TEST(BundleFetch, LevelBuffersAreTheBlocksUpToTheLevelAndItsIndices) {
  const CoreDocument core = two_level_core();
  EXPECT_EQ(level_buffers(core, 0), (std::vector<int>{1, 2}));
  EXPECT_EQ(level_buffers(core, 1), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(level_buffers(core, 1, true), (std::vector<int>{5, 7, 8}));
}

TEST(BundleFetch, MeshStepTakesTheFinestLevelThatFitsAndCountsOnlyMissingBytes) {
  const CoreDocument core = two_level_core();
  const auto at_1000_bytes_per_second = [](double bytes, std::size_t) { return bytes / 1000; };
  // Level 1 uncompressed is 20,000 bytes (20 s): in 10 s nothing fits beyond level 0 (8,000 bytes).
  MeshStep step = next_mesh_step(core, 0, 1, {}, at_1000_bytes_per_second, 10);
  EXPECT_FALSE(step.level);
  EXPECT_DOUBLE_EQ(step.estimate, 20);
  // Its meshopt copies are 5,000 bytes: they fit.
  step = next_mesh_step(core, 0, 1, {}, at_1000_bytes_per_second, 10, true);
  ASSERT_TRUE(step.level);
  EXPECT_EQ(*step.level, 1u);
  EXPECT_EQ(step.buffers, (std::vector<int>{5, 7, 8}));
  EXPECT_DOUBLE_EQ(step.estimate, 5);
  // With level 0's block held, only levels 1's two files remain.
  step = next_mesh_step(core, 0, 1, {1}, at_1000_bytes_per_second, 16);
  ASSERT_TRUE(step.level);
  EXPECT_DOUBLE_EQ(step.estimate, 16);
}

}  // namespace
}  // namespace texmesh
