// The texture tiles as written: every tile file and pack, decoded with the shared tables spliced in, and
// the tables checked against an independent computation from the level data in the same bundle.
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "../../converter/test/test_files.h"
#include "texmesh/bundle_validation.h"
#include "texmesh/convert.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/level_reader.h"
#include "texmesh/obj_reader.h"
#include "texmesh/tile_tables.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;

std::string expand(std::string uri, int q, int x, int y) {
  char qq[8];
  std::snprintf(qq, sizeof qq, "%03d", q);
  for (auto [key, value] : {std::pair<std::string, std::string>{"{q}", qq}, {"{x}", std::to_string(x)}, {"{y}", std::to_string(y)}})
    for (auto at = uri.find(key); at != std::string::npos; at = uri.find(key)) uri.replace(at, key.size(), value);
  return uri;
}

// Decodes a JPEG with TurboJPEG (independent of the converter's codec wrapper).
std::vector<std::uint8_t> decode(const std::vector<std::uint8_t>& jpeg, int& w, int& h, int channels) {
  tjhandle d = tjInitDecompress();
  int sub = 0, cs = 0;
  EXPECT_EQ(tjDecompressHeader3(d, jpeg.data(), jpeg.size(), &w, &h, &sub, &cs), 0) << tjGetErrorStr2(d);
  std::vector<std::uint8_t> px(std::size_t(w) * std::size_t(h) * std::size_t(channels));
  EXPECT_EQ(tjDecompress2(d, jpeg.data(), jpeg.size(), px.data(), w, w * channels, h, channels == 1 ? TJPF_GRAY : TJPF_RGB, 0), 0) << tjGetErrorStr2(d);
  tjDestroy(d);
  return px;
}

std::vector<std::uint8_t> splice(const std::vector<std::uint8_t>& tables, const std::vector<std::uint8_t>& tile) {
  std::vector<std::uint8_t> out(tables.begin(), tables.end() - 2);
  out.insert(out.end(), tile.begin() + 2, tile.end());
  return out;
}

class TilesOfScan : public testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!fs::is_directory(test::shared_data())) GTEST_SKIP() << "needs the shared test data at " << test::shared_data();
    ConvertOptions options;
    options.input = test::shared_data() / "meshes" / GetParam();
    options.outputDir = dir_.path() / "bundle";
    SilentProgress progress;
    core_ = convert(options, progress).coreFile;
    model_ = load_gltf(core_);
    ext_ = read_extension(model_);
    ASSERT_EQ(ext_.textures.size(), 1u);
    tex_ = ext_.textures[0];
    tables_ = read_tile_tables(model_, tex_, 0);
    input_ = read_obj(options.input, {}, progress);
  }
  int width(int x) const { return std::min<int>(int(tex_.tileWidth), int(tex_.width) - x * int(tex_.tileWidth)); }
  int height(int y) const { return std::min<int>(int(tex_.tileHeight), int(tex_.height) - y * int(tex_.tileHeight)); }
  test::TempDir dir_;
  fs::path core_;
  tinygltf::Model model_;
  StreamingExtension ext_;
  TiledTexture tex_;
  TileTables tables_;
  Scan input_;
};

TEST_P(TilesOfScan, EveryTileAtEveryQualityDecodesToItsSizeAndMatchesTheTables) {
  const fs::path dir = core_.parent_path();
  const std::size_t tiles = tex_.tileCount();
  for (std::size_t qi = 0; qi < tex_.qualities.size(); ++qi) {
    const int q = tex_.qualities[qi];
    const auto tables = test::file_bytes(dir / expand(tex_.jpegTablesUri, q, 0, 0));
    const auto pack = test::file_bytes(dir / expand(tex_.packUri, q, 0, 0));
    std::size_t offset = 0;
    for (std::uint32_t y = 0; y < tex_.rows; ++y)
      for (std::uint32_t x = 0; x < tex_.columns; ++x) {
        const std::size_t t = y * tex_.columns + x;
        const auto tile = test::file_bytes(dir / expand(tex_.tileUri, q, int(x), int(y)));
        ASSERT_EQ(tile.size(), tables_.size(qi, t, tiles)) << "q" << q << " tile " << x << "," << y;
        ASSERT_LE(offset + tile.size(), pack.size());
        ASSERT_TRUE(std::equal(tile.begin(), tile.end(), pack.begin() + std::ptrdiff_t(offset))) << "pack differs at q" << q << " tile " << t;
        offset += tile.size();
        int w = 0, h = 0;
        decode(splice(tables, tile), w, h, 3);
        ASSERT_EQ(w, width(int(x)));
        ASSERT_EQ(h, height(int(y)));
      }
    EXPECT_EQ(offset, pack.size()) << "the pack is exactly the tiles in order";
  }
}

TEST_P(TilesOfScan, UniformQualityReassemblyMatchesTheTextureWithinJpegError) {
  const fs::path dir = core_.parent_path();
  Pixels source = load_pixels(input_.textures[0]);
  const int c = source.channels, W = source.width, H = source.height;
  for (int q : {40, 90}) {
    const std::size_t qi = std::size_t(std::find(tex_.qualities.begin(), tex_.qualities.end(), q) - tex_.qualities.begin());
    ASSERT_LT(qi, tex_.qualities.size());
    const auto tables = test::file_bytes(dir / expand(tex_.jpegTablesUri, q, 0, 0));
    std::vector<std::uint8_t> whole(std::size_t(W) * std::size_t(H) * 3, 0);
    for (std::uint32_t y = 0; y < tex_.rows; ++y)
      for (std::uint32_t x = 0; x < tex_.columns; ++x) {
        if (!tables_.used[y * tex_.columns + x]) continue;
        int w = 0, h = 0;
        const auto px = decode(splice(tables, test::file_bytes(dir / expand(tex_.tileUri, q, int(x), int(y)))), w, h, 3);
        for (int yy = 0; yy < h; ++yy)
          std::copy(px.begin() + std::ptrdiff_t(yy * w * 3), px.begin() + std::ptrdiff_t((yy + 1) * w * 3),
                    whole.begin() + std::ptrdiff_t(((std::size_t(y) * tex_.tileHeight + std::size_t(yy)) * std::size_t(W) + x * tex_.tileWidth) * 3));
      }
    // Error against the source, in used tiles, at tile borders and inside them.
    double border = 0, inside = 0, squared = 0;
    std::size_t nb = 0, ni = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t t = std::size_t(y / int(tex_.tileHeight)) * tex_.columns + std::size_t(x / int(tex_.tileWidth));
        if (!tables_.used[t]) continue;
        double e = 0;
        for (int k = 0; k < 3; ++k) {
          const double s = source.data[(std::size_t(y) * std::size_t(W) + std::size_t(x)) * std::size_t(c) + std::size_t(std::min(k, c - 1))];
          const double diff = s - whole[(std::size_t(y) * std::size_t(W) + std::size_t(x)) * 3 + std::size_t(k)];
          e += std::fabs(diff);
          if (k < std::min(c, 3)) squared += diff * diff / std::min(c, 3);
        }
        const bool at_border = x % int(tex_.tileWidth) == 0 || x % int(tex_.tileWidth) == int(tex_.tileWidth) - 1 ||
                               y % int(tex_.tileHeight) == 0 || y % int(tex_.tileHeight) == int(tex_.tileHeight) - 1;
        (at_border ? border : inside) += e / 3;
        (at_border ? nb : ni) += 1;
      }
    const double mean_border = border / double(nb), mean_inside = inside / double(ni);
    EXPECT_LT(mean_inside, q == 90 ? 3.0 : 8.0) << "q" << q << ": more than JPEG's own error";
    EXPECT_LT(mean_border, 1.5 * mean_inside + 0.5) << "q" << q << ": a seam at tile borders";
    // The distortion table says the same within what its weighting (reached texels only, by surface)
    // can change: its mean squared error and this one over every texel of the used tiles, across the
    // mip levels it counts as the spec defines them (RateDistortion: each level's blocks' mean errors,
    // 4^m times, averaged over the levels).
    ASSERT_TRUE(tables_.rd && tex_.rateDistortion);
    const int levels = tex_.rateDistortion->mipLevels;
    EXPECT_EQ(levels, 3) << "the writer counts full resolution and two mip levels below it";
    double multiscale = squared;
    for (int m = 1; m < levels; ++m) {
      const int b = 1 << m;
      double level = 0;
      for (std::uint32_t t = 0; t < tex_.tileCount(); ++t) {
        if (!tables_.used[t]) continue;
        const int tx0 = int(t % tex_.columns * tex_.tileWidth), ty0 = int(t / tex_.columns * tex_.tileHeight);
        const int tx1 = std::min(W, tx0 + int(tex_.tileWidth)), ty1 = std::min(H, ty0 + int(tex_.tileHeight));
        for (int by = ty0; by < ty1; by += b)
          for (int bx = tx0; bx < tx1; bx += b) {
            double n = 0, sq = 0;
            double sums[3] = {0, 0, 0};
            for (int y = by; y < std::min(ty1, by + b); ++y)
              for (int x = bx; x < std::min(tx1, bx + b); ++x, n += 1)
                for (int k = 0; k < std::min(c, 3); ++k)
                  sums[k] += source.data[(std::size_t(y) * std::size_t(W) + std::size_t(x)) * std::size_t(c) + std::size_t(k)] -
                             double(whole[(std::size_t(y) * std::size_t(W) + std::size_t(x)) * 3 + std::size_t(k)]);
            for (int k = 0; k < std::min(c, 3); ++k) sq += (sums[k] / n) * (sums[k] / n);
            level += n * sq / std::min(c, 3);
          }
      }
      multiscale += double(1 << (2 * m)) * level;
    }
    multiscale /= levels;
    double table_se = 0;
    for (std::size_t t = 0; t < tex_.tileCount(); ++t) table_se += tables_.rd->distortions[qi * tex_.tileCount() + t];
    const double table_mse = table_se / double(tex_.rateDistortion->coveredTexels), measured_mse = multiscale / double(nb + ni);
    EXPECT_GT(table_mse, measured_mse / 3) << "q" << q;
    EXPECT_LT(table_mse, measured_mse * 3) << "q" << q;
  }
  ASSERT_TRUE(tables_.rd);
  const std::size_t tiles = tex_.tileCount(), top = tex_.qualities.size() - 1;
  auto total = [&](std::size_t k) {
    double s = 0;
    for (std::size_t t = 0; t < tiles; ++t) s += tables_.rd->distortions[k * tiles + t];
    return s;
  };
  EXPECT_LT(total(top), total(top / 2));
  EXPECT_LT(total(top / 2), total(0));
}

// f, eta and q recomputed here from the bundle's own level data and the spec's equations.
TEST_P(TilesOfScan, FeatureCountsAndQualitiesFollowTheSpecFromTheLevelData) {
  const std::size_t tiles = tex_.tileCount();
  for (std::size_t k = 0; k < ext_.levels.size(); ++k) {
    const LevelGeometry g = read_level_geometry(model_, ext_, k);
    std::vector<std::uint8_t> of_texture(g.vertexCount(), 0);
    for (const auto& p : g.primitives)
      if (model_.materials[std::size_t(p.material)].pbrMetallicRoughness.baseColorTexture.index == tex_.texture)
        for (std::uint32_t v : p.indices) of_texture[v] = 1;
    std::vector<std::uint32_t> f(tiles, 0);
    for (std::size_t v = 0; v < g.vertexCount(); ++v) {
      if (!of_texture[v]) continue;
      const double u = g.texcoords[2 * v] - std::floor(g.texcoords[2 * v]), w = g.texcoords[2 * v + 1] - std::floor(g.texcoords[2 * v + 1]);
      const auto x = std::min<std::uint32_t>(tex_.columns - 1, std::uint32_t(u * tex_.width) / tex_.tileWidth);
      const auto y = std::min<std::uint32_t>(tex_.rows - 1, std::uint32_t(w * tex_.height) / tex_.tileHeight);
      ++f[y * tex_.columns + x];
    }
    ASSERT_EQ(f, tables_.scales[k].featureCounts) << "level " << k;
    std::uint32_t lo = ~0u, hi = 0;
    for (std::size_t t = 0; t < tiles; ++t)
      if (tables_.used[t]) lo = std::min(lo, f[t]), hi = std::max(hi, f[t]);
    const TileScale& s = tex_.scales[k];
    double mean = 0;
    std::size_t used = 0;
    for (std::size_t t = 0; t < tiles; ++t)
      if (tables_.used[t]) mean += hi > lo ? double(f[t] - lo) / double(hi - lo) : 0.0, ++used;
    EXPECT_NEAR(s.meanEta, mean / double(used), 1e-12);
    const auto& table = tables_.scales[k];
    for (std::uint32_t gi = 0; gi < s.gamma.count; gi += 7) {
      const double gamma = s.gamma.first + s.gamma.step * gi;
      std::uint64_t total = 0;
      for (std::size_t t = 0; t < tiles; ++t) {
        if (!tables_.used[t]) continue;
        const double eta = hi > lo ? double(f[t] - lo) / double(hi - lo) : 0.0;
        const double q = std::clamp(s.defaultQuality + (eta - gamma) * s.deltaQ, double(s.qualityRange[0]), double(s.qualityRange[1]));
        const int chosen = tex_.qualities[table.qualities[gi * tiles + t]];
        ASSERT_LE(std::fabs(chosen - q), 5.0 / 2 + 1e-9) << "level " << k << " Gamma " << gamma << " tile " << t;  // nearest 5-step entry
        ASSERT_GE(chosen, s.qualityRange[0]);
        ASSERT_LE(chosen, s.qualityRange[1]);
        total += tables_.size(table.qualities[gi * tiles + t], t, tiles);
      }
      ASSERT_EQ(total, table.totalSizes[gi]) << "D(Gamma) is the sum of the chosen sizes";
    }
    for (std::size_t gi = 1; gi < table.totalSizes.size(); ++gi) ASSERT_LE(table.totalSizes[gi], table.totalSizes[gi - 1]) << "D grows with Gamma at " << gi;
    if (k > 0) {
      EXPECT_GE(s.defaultQuality, tex_.scales[k - 1].defaultQuality) << "Q_i rises toward finer levels";
    }
  }
}

TEST_P(TilesOfScan, TheCoreTextureIsAReducedJpeg) {
  const auto& image = model_.images.at(std::size_t(model_.textures.at(std::size_t(tex_.texture)).source));
  const auto bytes = test::file_bytes(core_.parent_path() / image.uri);
  int w = 0, h = 0;
  decode(bytes, w, h, 3);
  EXPECT_LE(std::max(w, h), 1024);
  EXPECT_NEAR(double(w) / h, double(tex_.width) / tex_.height, 0.01);
}

// With more than one core the texture's work runs beside the level chain (and the tiles a coarser level
// adds are encoded afterwards); with one it runs after it. Both give the same bundle, byte for byte.
TEST_P(TilesOfScan, OneThreadWritesTheSameBundle) {
  ConvertOptions options;
  options.input = test::shared_data() / "meshes" / GetParam();
  options.outputDir = dir_.path() / "one_thread";
  options.lod.threads = 1;
  options.tiles.threads = 1;
  SilentProgress progress;
  const ConvertResult one = convert(options, progress);
  const fs::path many = core_.parent_path();
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(many)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path other = options.outputDir / e.path().lexically_relative(many);
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(test::file_bytes(e.path()), test::file_bytes(other)) << other;
  }
  EXPECT_EQ(files, one.files.size());
}

// The converter's self-check skips decoding a tile its ladder decoded, recognised by the fingerprint of
// the spliced stream read back. A tile damaged on disk (its size unchanged, so only decoding can tell) is
// another stream, so it is decoded and caught, though its intact stream was decoded before.
TEST_P(TilesOfScan, ATileDamagedAfterItWasDecodedIsDecodedAgainAndCaught) {
  const fs::path dir = core_.parent_path();
  const std::size_t tiles = tex_.tileCount();
  ValidationOptions deep;
  deep.deep = true;
  for (std::size_t qi = 0; qi < tex_.qualities.size(); ++qi) {
    const int q = tex_.qualities[qi];
    const auto tables = test::file_bytes(dir / expand(tex_.jpegTablesUri, q, 0, 0));
    // In tile order, not sorted: any order will do.
    for (std::uint32_t y = 0; y < tex_.rows; ++y)
      for (std::uint32_t x = 0; x < tex_.columns; ++x)
        deep.decodedBefore.push_back(stream_fingerprint(splice(tables, test::file_bytes(dir / expand(tex_.tileUri, q, int(x), int(y))))));
  }
  ValidationResult checked = validate_bundle(core_, deep);
  EXPECT_TRUE(checked.violations.empty()) << checked.violations.front().message;
  EXPECT_EQ(checked.tilesDecoded, tiles * tex_.qualities.size());

  // The largest used tile at the top quality, its scan data overwritten in the pack the validator reads.
  const std::size_t qi = tex_.qualities.size() - 1;
  std::size_t damaged = 0, offset = 0, damaged_offset = 0;
  for (std::size_t t = 0; t < tiles; ++t) {
    if (tables_.used[t] && tables_.size(qi, t, tiles) > tables_.size(qi, damaged, tiles)) damaged = t, damaged_offset = offset;
    offset += tables_.size(qi, t, tiles);
  }
  const fs::path pack = dir / expand(tex_.packUri, tex_.qualities[qi], 0, 0);
  std::vector<std::uint8_t> bytes = test::file_bytes(pack);
  const std::size_t length = tables_.size(qi, damaged, tiles);
  std::fill(bytes.begin() + std::ptrdiff_t(damaged_offset + length / 2), bytes.begin() + std::ptrdiff_t(damaged_offset + length - 2), std::uint8_t(0xFF));
  std::ofstream(pack, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  checked = validate_bundle(core_, deep);
  ASSERT_EQ(checked.violations.size(), 1u);
  EXPECT_EQ(checked.violations[0].rule, 12);
  const std::string where = "tile (" + std::to_string(damaged % tex_.columns) + ", " + std::to_string(damaged / tex_.columns) + ")";
  EXPECT_NE(checked.violations[0].message.find(where), std::string::npos) << checked.violations[0].message;

  // Told that the damaged stream too was decoded before, the check takes the caller's word for it.
  const std::vector<std::uint8_t> tile(bytes.begin() + std::ptrdiff_t(damaged_offset), bytes.begin() + std::ptrdiff_t(damaged_offset + length));
  deep.decodedBefore.push_back(stream_fingerprint(splice(test::file_bytes(dir / expand(tex_.jpegTablesUri, tex_.qualities[qi], 0, 0)), tile)));
  EXPECT_TRUE(validate_bundle(core_, deep).violations.empty());
}

INSTANTIATE_TEST_SUITE_P(Scans, TilesOfScan, testing::Values("spot/spot.obj", "danish_statue_maria/Maria.obj"), [](const auto& param_info) {
  return fs::path(param_info.param).stem().string();
});

}  // namespace
}  // namespace texmesh
