#include "texmesh/tile_addressing.h"

#include <gtest/gtest.h>

namespace texmesh {
namespace {

TiledTexture grid(std::uint32_t w, std::uint32_t h, std::uint32_t tw, std::uint32_t th) {
  TiledTexture t;
  t.width = w;
  t.height = h;
  t.tileWidth = tw;
  t.tileHeight = th;
  t.columns = (w + tw - 1) / tw;
  t.rows = (h + th - 1) / th;
  return t;
}

TEST(TileAddressing, TemplatesExpandQualityInThreeDigitsAndPositionsInDecimal) {
  EXPECT_EQ(expand_uri_template("tiles/0/q{q}/{x}_{y}.jpg", 5, 12, 3), "tiles/0/q005/12_3.jpg");
  EXPECT_EQ(expand_uri_template("tiles/0/q{q}.pack", 100), "tiles/0/q100.pack");
  EXPECT_EQ(expand_uri_template("a{b}{q}{", 80), "a{b}080{");  // unknown or unclosed braces stay as they are
}

TEST(TileAddressing, EdgeTilesAreNarrowerAndLower) {
  const TiledTexture t = grid(1000, 600, 256, 256);  // 4 x 3 tiles, last column 232 wide, last row 88 high
  ASSERT_EQ(t.tileCount(), 12u);
  const TileRect first = tile_rect(t, 0);
  EXPECT_EQ(first.width, 256u);
  EXPECT_EQ(first.height, 256u);
  const TileRect last = tile_rect(t, 11);
  EXPECT_EQ(last.column, 3u);
  EXPECT_EQ(last.row, 2u);
  EXPECT_EQ(last.x0, 768u);
  EXPECT_EQ(last.y0, 512u);
  EXPECT_EQ(last.width, 232u);
  EXPECT_EQ(last.height, 88u);
  std::uint64_t area = 0;
  for (std::uint32_t i = 0; i < t.tileCount(); ++i) area += std::uint64_t(tile_rect(t, i).width) * tile_rect(t, i).height;
  EXPECT_EQ(area, 1000u * 600u);  // the tiles cover the texture exactly
}

TEST(TileAddressing, PackOffsetsArePrefixSumsOfTheSizesPerQuality) {
  TiledTexture t = grid(32, 16, 16, 16);
  t.qualities = {50, 90};
  TileTables tables;
  tables.sizes = {100, 7, 300, 11};  // [quality][tile]
  const auto offsets = pack_offsets(t, tables);
  ASSERT_EQ(offsets.size(), 2u);
  EXPECT_EQ(offsets[0], (std::vector<std::uint64_t>{0, 100, 107}));
  EXPECT_EQ(offsets[1], (std::vector<std::uint64_t>{0, 300, 311}));
}

}  // namespace
}  // namespace texmesh
