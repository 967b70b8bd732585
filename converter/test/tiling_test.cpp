#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <limits>
#include <numeric>

#include "feature_stats.h"
#include "jpeg_ladder.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"
#include "texture_tiles.h"
#include "tile_grid.h"
#include "texmesh/uv_coverage.h"

namespace texmesh {
namespace {

TEST(TileGrid, DefaultsFollowThePapersFinding) {
  struct Case {
    int w, h, tile, columns, rows;
  };
  for (const Case& c : {Case{2048, 2048, 128, 16, 16}, Case{4096, 4096, 256, 16, 16}, Case{1024, 1024, 128, 8, 8}, Case{8192, 4096, 512, 16, 8},
                        Case{5926, 2963, 384, 16, 8}, Case{249, 250, 128, 2, 2}, Case{1, 1, 16, 1, 1}, Case{17, 4099, 272, 1, 16}}) {
    const TileGrid g = plan_tile_grid(c.w, c.h, {});
    EXPECT_EQ(std::max(g.tileWidth, g.tileHeight), c.tile) << c.w << "x" << c.h;  // a narrow texture gets narrower tiles
    EXPECT_EQ(g.tileWidth % 16, 0);
    EXPECT_EQ(g.columns, c.columns) << c.w << "x" << c.h;
    EXPECT_EQ(g.rows, c.rows) << c.w << "x" << c.h;
    EXPECT_LE(g.count(), 256);
    // the tiles cover the texture exactly: the last column and row are narrower, never empty
    int covered_w = 0, covered_h = 0;
    for (int x = 0; x < g.columns; ++x) {
      covered_w += g.w(x);
      EXPECT_GT(g.w(x), 0);
    }
    for (int y = 0; y < g.rows; ++y) {
      covered_h += g.h(y);
      EXPECT_GT(g.h(y), 0);
    }
    EXPECT_EQ(covered_w, c.w);
    EXPECT_EQ(covered_h, c.h);
  }
}

// The request's own ranges (a multiple of 16, at most 16x16) are check_convert_options' (ConvertOptions
// tests); what depends on the texture stays here.
TEST(TileGrid, RequestsAreHonouredAndATileSizeTooFineForTheTextureIsRefused) {
  TileGridRequest r;
  r.columns = 4;
  r.rows = 2;
  const TileGrid g = plan_tile_grid(2048, 1024, r);
  EXPECT_EQ(g.columns, 4);
  EXPECT_EQ(g.rows, 2);
  EXPECT_EQ(g.tileWidth, 512);
  r = {};
  r.tileSize = 64;
  EXPECT_THROW(plan_tile_grid(2048, 2048, r), UserError);  // 32x32 tiles
  EXPECT_NO_THROW(plan_tile_grid(1024, 1024, r));          // 16x16
}

TEST(TileGrid, TilesAndTexelsTheUvsReach) {
  const TileGrid g = plan_tile_grid(512, 512, {});  // 4 x 4 tiles of 128
  // One small triangle inside tile (1, 2), one crossing the u = 1 seam into tiles (3, 0) and (0, 0).
  const std::vector<float> uv = {0.30f, 0.55f, 0.40f, 0.55f, 0.30f, 0.70f, 0.95f, 0.10f, 1.05f, 0.10f, 0.95f, 0.20f};
  const std::vector<std::uint32_t> tris = {0, 1, 2, 3, 4, 5};
  TiledTexture record;
  record.width = record.height = 512;
  record.tileWidth = record.tileHeight = std::uint32_t(g.tileWidth);
  record.columns = record.rows = std::uint32_t(g.columns);
  const auto used = tiles_reached(record, uv, tris);
  std::vector<int> on;
  for (int t = 0; t < g.count(); ++t)
    if (used[std::size_t(t)]) on.push_back(t);
  EXPECT_EQ(on, (std::vector<int>{0, 3, 2 * 4 + 1}));
  EXPECT_EQ(g.tile_of(0.35f, 0.6f), 2 * 4 + 1);
  EXPECT_EQ(g.tile_of(1.25f, -0.75f), 1 * 4 + 1);  // wrapped into [0, 1)

  const auto texels = texels_reached(512, 512, uv, tris);
  const std::size_t inside = std::size_t(0.35 * 512) + std::size_t(0.6 * 512) * 512, outside = 10 + 400 * 512;
  EXPECT_EQ(texels[inside], 1);
  EXPECT_EQ(texels[outside], 0);
}

TEST(TileGrid, HostileTextureCoordinatesReachTilesWithoutOverflow) {
  // A validate fuzz input: one corner 4.4e20 textures away, one NaN. The cell indices once overflowed int.
  TiledTexture record;
  record.width = record.height = 512;
  record.tileWidth = record.tileHeight = 128;
  record.columns = record.rows = 4;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> uv = {0.1f, 0.1f, 4.4e20f, 0.2f, 0.3f, -4.4e20f, 0.5f, 0.5f, nan, 0.5f, 0.6f, nan};
  const std::vector<std::uint32_t> tris = {0, 1, 2, 3, 4, 5};
  const auto used = tiles_reached(record, uv, tris);
  ASSERT_EQ(used.size(), 16u);
  EXPECT_EQ(used[0], 1) << "the tile of the finite corner is reached";
}

TEST(FeatureStats, EtaFollowsEquation4OverUsedTiles) {
  const TileGrid g = plan_tile_grid(256, 256, {});  // 2 x 2 of 128
  // 3 vertices in tile 0, 1 in tile 1, none in tile 2; tile 3 unused.
  const std::vector<float> uv = {0.1f, 0.1f, 0.2f, 0.2f, 0.3f, 0.3f, 0.7f, 0.2f};
  const std::vector<std::uint32_t> vertices = {0, 1, 2, 3};
  const FeatureStats s = feature_statistics(g, uv, vertices, {1, 1, 1, 0});
  EXPECT_EQ(s.counts, (std::vector<std::uint32_t>{3, 1, 0, 0}));
  EXPECT_EQ(s.fMin, 0u);
  EXPECT_EQ(s.fMax, 3u);
  EXPECT_DOUBLE_EQ(s.eta[0], 1.0);
  EXPECT_DOUBLE_EQ(s.eta[1], 1.0 / 3);
  EXPECT_DOUBLE_EQ(s.eta[2], 0.0);
  EXPECT_DOUBLE_EQ(s.meanEta, (1.0 + 1.0 / 3) / 3);
}

TEST(FeatureStats, QualityFollowsEquation5ClampedAndSnapped) {
  const std::vector<int> ladder = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  const QualityRule rule{80, 40, 90, 60};
  EXPECT_EQ(ladder[quality_index(0.5, 0.5, rule, ladder)], 80);   // eta = Gamma: Q_i
  EXPECT_EQ(ladder[quality_index(0.6, 0.5, rule, ladder)], 90);   // 86 -> nearest 90
  EXPECT_EQ(ladder[quality_index(1.0, 0.0, rule, ladder)], 90);   // 140 clamped to the upper bound
  EXPECT_EQ(ladder[quality_index(0.0, 1.0, rule, ladder)], 40);   // 20 clamped to the lower bound
  EXPECT_EQ(ladder[quality_index(0.25, 0.5, rule, ladder)], 60);  // 65: a tie goes to the lower entry
}

TEST(FeatureStats, TotalSizeNeverGrowsWithGamma) {
  const std::vector<int> ladder = {10, 40, 70, 100};
  const std::size_t tiles = 3;
  std::vector<std::uint32_t> sizes;  // grows with quality, tile by tile
  for (std::uint32_t q = 0; q < ladder.size(); ++q)
    for (std::uint32_t t = 0; t < tiles; ++t) sizes.push_back(100 * (q + 1) + t);
  FeatureStats s;
  s.counts = {5, 2, 0};
  s.eta = {1.0, 0.4, 0.0};
  const GammaLookup g = gamma_table(s, {70, 10, 100, 60}, ladder, sizes, {1, 1, 1}, -1, 0.02, 151);
  for (std::size_t k = 1; k < g.totalSizes.size(); ++k) EXPECT_LE(g.totalSizes[k], g.totalSizes[k - 1]);
  EXPECT_EQ(g.totalSizes.front(), 400u + 401 + 402);  // Gamma -1: every tile at the top
  EXPECT_EQ(g.totalSizes.back(), 100u + 101 + 102);   // Gamma 2: every tile at the bottom
}

TEST(JpegTables, SplicedTileDecodesLikeTheFullStream) {
  std::vector<std::uint8_t> px(48 * 32 * 3);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint8_t>((i * 37) % 251);
  JpegEncoder encoder;
  const auto full = encoder.encode({px.data(), 48, 32, 48 * 3, 3}, 75);
  const JpegParts parts = split_jpeg_tables(full);
  EXPECT_LT(parts.tile.size() + 500, full.size()) << "the tables are most of a small tile";
  int w1 = 0, h1 = 0, w2 = 0, h2 = 0;
  const auto a = decode_jpeg(full, 3, w1, h1);
  const auto b = decode_jpeg(splice_jpeg_tables(parts.tables, parts.tile), 3, w2, h2);
  EXPECT_EQ(w2, 48);
  EXPECT_EQ(h2, 32);
  EXPECT_EQ(a, b);
  // Tables depend on the quality only: another image of the same quality shares them.
  std::vector<std::uint8_t> other(16 * 16 * 3, 90);
  EXPECT_EQ(split_jpeg_tables(encoder.encode({other.data(), 16, 16, 48, 3}, 75)).tables, parts.tables);
  EXPECT_THROW(split_jpeg_tables(std::vector<std::uint8_t>{1, 2, 3, 4}), std::runtime_error);
}

TEST(TileTables, LittleEndianRoundTrip) {
  const std::vector<std::uint32_t> a = {1, 0x01020304u, 0xFFFFFFFFu};
  const auto bytes = table_bytes(a);
  ASSERT_EQ(bytes.size(), 12u);
  EXPECT_EQ(bytes[4], 0x04);
  EXPECT_EQ(bytes[7], 0x01);
  const std::vector<std::uint64_t> b = {0x0102030405060708ull};
  EXPECT_EQ(table_bytes(b)[0], 0x08);
}

// Its checks (ascending, 1..100, both bounds on it) are check_convert_options' (ConvertOptions tests).
// A tile a coarser level reaches, found after the ladder was encoded without it: encoding it then gives
// the bundle the ladder would have had with it from the start, byte for byte, figure for figure.
TEST(Ladder, TilesFoundUsedLaterEndAsIfUsedFromTheStart) {
  namespace fs = std::filesystem;
  Pixels px;
  px.width = 96;
  px.height = 64;
  px.channels = 3;
  px.data.resize(96 * 64 * 3);
  std::mt19937 random(7);
  for (std::size_t i = 0; i < px.data.size(); ++i) px.data[i] = std::uint8_t((i / 3 % 96) * 2 + random() % 40);
  const std::vector<float> weights(96 * 64, 1.0f);
  const fs::path root = fs::temp_directory_path() / ("texmesh_ladder_" + std::to_string(random()));
  auto job_in = [&](const fs::path& folder, std::vector<std::uint8_t> used) {
    LadderJob job;
    job.pixels = &px;
    TileGridRequest request;
    request.tileSize = 32;
    job.grid = plan_tile_grid(96, 64, request);
    job.qualities = {20, 60, 95};
    job.used = std::move(used);
    job.folder = folder;
    job.tileUri = "t/q{q}/{x}_{y}.jpg";
    job.tablesUri = "t/q{q}/tables.jpg";
    job.packUri = "t/q{q}.pack";
    job.weights = &weights;
    return job;
  };
  SilentProgress quiet;
  const std::vector<std::uint8_t> all = {1, 1, 0, 1, 1, 1}, fewer = {1, 0, 0, 1, 1, 0};  // 3x2 tiles
  const LadderResult whole = encode_ladder(job_in(root / "whole", all), quiet);
  LadderResult later = encode_ladder(job_in(root / "later", fewer), quiet);
  encode_more_tiles(job_in(root / "later", all), {1, 5}, later, quiet);
  EXPECT_EQ(later.sizes, whole.sizes);
  EXPECT_EQ(later.distortions, whole.distortions);
  auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(root / "whole")) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path other = root / "later" / e.path().lexically_relative(root / "whole");
    EXPECT_EQ(bytes(e.path()), bytes(other)) << other;
  }
  EXPECT_EQ(files, 3u * (6 + 2)) << "per quality: six tiles, the tables and the pack";
  fs::remove_all(root);
}

TEST(QualityLadder, DefaultsToTenToAHundredInFives) {
  TileOptions o;
  const auto ladder = quality_ladder(o);
  EXPECT_EQ(ladder.size(), 19u);
  EXPECT_EQ(ladder.front(), 10);
  EXPECT_EQ(ladder.back(), 100);
  o.ladder = {20, 50, 100};
  EXPECT_EQ(quality_ladder(o), o.ladder);
}

}  // namespace
}  // namespace texmesh
