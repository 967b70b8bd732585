#include "texmesh/recorded_tiles.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// Three tiles of texture 0 on a ladder of 40, 70 and 95, sizes 100, 200 and 300 bytes.
TilePlan three_tile_plan() {
  TilePlan plan;
  for (std::uint32_t tile : {7u, 3u, 9u}) {
    TileItem item;
    item.tile = tile;
    item.qualities = {40, 70, 95};
    item.sizes = {100, 200, 300};
    item.high = 2;
    plan.items.push_back(item);
  }
  return plan;
}

TEST(RecordedTiles, AsksForTheRecordingInOrderAndMarksSecondCopiesAsUpgrades) {
  const TilePlan plan = three_tile_plan();
  std::vector<std::string> problems;
  auto s = make_recorded_scheduler(plan, {{0, 3, 40}, {0, 7, 95}, {0, 3, 70}}, problems);
  EXPECT_TRUE(problems.empty());
  auto r = s->next(0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->item, 1u);
  EXPECT_EQ(r->quality, 0u);
  EXPECT_EQ(r->bytes, 100u);
  EXPECT_FALSE(r->upgrade);
  s->completed(*r, 0.1);
  r = s->next(0.1);
  EXPECT_EQ(r->item, 0u);
  EXPECT_EQ(r->quality, 2u);
  s->completed(*r, 0.1);
  r = s->next(0.2);
  EXPECT_EQ(r->item, 1u);
  EXPECT_EQ(r->quality, 1u);
  EXPECT_TRUE(r->upgrade);
  s->completed(*r, 0.1);
  EXPECT_FALSE(s->next(0.3));
}

TEST(RecordedTiles, RetriesAFailedTileThenGivesItUp) {
  const TilePlan plan = three_tile_plan();
  std::vector<std::string> problems;
  auto s = make_recorded_scheduler(plan, {{0, 9, 70}, {0, 7, 40}}, problems);
  for (int attempt = 0; attempt < kMaxTileAttempts; ++attempt) {
    const auto r = s->next(0);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->item, 2u);
    s->failed(*r, 0.1);
  }
  EXPECT_EQ(s->dropped(), std::vector<std::size_t>{2});
  const auto r = s->next(1);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->item, 0u);
}

TEST(RecordedTiles, SkipsWhatThePlanDoesNotHaveAndSaysSo) {
  const TilePlan plan = three_tile_plan();
  std::vector<std::string> problems;
  auto s = make_recorded_scheduler(plan, {{0, 5, 40}, {1, 7, 40}, {0, 7, 50}, {0, 9, 95}}, problems);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("tile 5 of texture 0"), std::string::npos);
  EXPECT_NE(problems[1].find("tile 7 of texture 1"), std::string::npos);
  EXPECT_NE(problems[2].find("quality 50"), std::string::npos);
  const auto r = s->next(0);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->item, 2u);
}

TEST(RecordedTiles, ReadsArrivedTilesAndTheLevelFromAReport) {
  const auto path = std::filesystem::temp_directory_path() / "texmesh_recorded_tiles_test.json";
  std::ofstream(path) << R"({"level": {"reached": 3}, "texture": {"tiles": [
      {"texture": 0, "tile": 4, "quality": 70},
      {"texture": 0, "tile": 5, "quality": 95, "fault": "HTTP 500"},
      {"texture": 0, "tile": 6, "quality": 95, "cancelled": true, "fault": "cancelled at the deadline"},
      {"texture": 0, "tile": 4, "quality": 95, "upgrade": true}]}})";
  const RecordedTiles got = read_recorded_tiles(path.string());
  ASSERT_TRUE(got.level);
  EXPECT_EQ(*got.level, 3u);
  ASSERT_EQ(got.tiles.size(), 2u);
  EXPECT_EQ(got.tiles[1].tile, 4u);
  EXPECT_EQ(got.tiles[1].quality, 95);
  std::ofstream(path) << R"({"level": {"reached": 3}})";
  EXPECT_THROW(read_recorded_tiles(path.string()), UserError);
  std::ofstream(path) << R"({"texture": {"tiles": [{"texture": "zero"}]}})";
  EXPECT_THROW(read_recorded_tiles(path.string()), UserError);
  std::filesystem::remove(path);
}

TEST(RecordedTiles, ASessionOfTheProgressiveStreamIsTheCountOfItsStepsThatCame) {
  const auto path = std::filesystem::temp_directory_path() / "texmesh_recorded_steps_test.json";
  std::ofstream(path) << R"({"level": {"reached": 2}, "texture": {"tiles": [
      {"texture": 0, "tile": 4, "quality": 0, "scans": 2},
      {"texture": 0, "tile": 9, "quality": 0, "scans": 1},
      {"texture": 0, "tile": 4, "quality": 0, "scans": 5, "upgrade": true},
      {"texture": 0, "tile": 6, "quality": 0, "cancelled": true, "fault": "cancelled at the deadline"}]}})";
  const RecordedTiles got = read_recorded_tiles(path.string());
  ASSERT_TRUE(got.streamSteps);
  EXPECT_EQ(*got.streamSteps, 3u) << "the cut request's partial step is not one that came";
  EXPECT_TRUE(got.tiles.empty());
  // Steps and ladder tiles in one report: no session makes both.
  std::ofstream(path) << R"({"texture": {"tiles": [{"texture": 0, "tile": 4, "quality": 0, "scans": 2}, {"texture": 0, "tile": 5, "quality": 70}]}})";
  EXPECT_THROW(read_recorded_tiles(path.string()), UserError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace texmesh
