// The progressive tiles as written (spec/README.md, ProgressiveTiles), read back by the spec alone: every
// tile reassembled from the stream file and decoded with TurboJPEG, and the stream's order judged
// against the naive choice, every tile at one ladder quality, at the same bytes.
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cmath>
#include <cstdio>

#include "../../converter/test/test_files.h"
#include "texmesh/convert.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_io.h"
#include "texmesh/obj_reader.h"
#include "texmesh/accessor_data.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/stream_session.h"
#include "texmesh/tile_tables.h"
#include "texmesh/transport.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;

class ProgressiveTilesOfScan : public testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!fs::is_directory(test::shared_data())) GTEST_SKIP() << "needs the shared test data at " << test::shared_data();
    ConvertOptions options;
    options.input = test::shared_data() / "meshes" / GetParam();
    options.outputDir = dir_.path() / "bundle";
    options.tiles.progressive = true;
    SilentProgress progress;
    core_ = convert(options, progress).coreFile;
    model_ = load_gltf(core_);
    const StreamingExtension ext = read_extension(model_);
    ASSERT_EQ(ext.textures.size(), 1u);
    tex_ = ext.textures[0];
    ASSERT_TRUE(tex_.progressive && tex_.rateDistortion);
    tables_ = read_tile_tables(model_, tex_, 0);
    EXPECT_FALSE(tables_.progressive) << "a client reads the tables it fetched, not the progressive ones";
    tables_.progressive = read_progressive_tables(model_, tex_, 0, tables_.used);
    source_ = load_pixels(read_obj(options.input, {}, progress).textures[0]);
  }
  // Every tile's pixels after the stream's first `steps` steps, read from the file by the spec alone and
  // decoded with TurboJPEG (empty for a tile no step reached); `filled`: how many bytes the steps' scans
  // take after the header.
  std::vector<std::vector<std::uint8_t>> tiles_after(std::size_t steps, std::size_t* filled = nullptr) {
    const ProgressiveTiles& p = *tex_.progressive;
    const std::vector<std::uint8_t> file = test::file_bytes(core_.parent_path() / p.uri);
    EXPECT_EQ(file.size(), p.byteLength);
    const std::size_t tiles = tex_.tileCount(), scans = p.scans;
    std::vector<std::vector<std::vector<std::uint8_t>>> data(tiles);
    std::size_t at = p.headerLength;
    for (std::size_t i = 0; i < steps; ++i) {
      const std::size_t t = tables_.progressive->steps[2 * i], n = tables_.progressive->steps[2 * i + 1];
      for (std::size_t k = data[t].size(); k < n; ++k) {
        const std::size_t size = tables_.progressive->scanSizes[t * scans + k];
        data[t].emplace_back(file.begin() + std::ptrdiff_t(at), file.begin() + std::ptrdiff_t(at + size));
        at += size;
      }
    }
    if (filled) *filled = at - p.headerLength;
    std::vector<std::vector<std::uint8_t>> out(tiles);
    tjhandle decoder = tjInitDecompress();
    for (std::size_t t = 0; t < tiles; ++t) {
      if (data[t].empty()) continue;
      const StreamStrip& strip = p.strips[tables_.progressive->tileStrips[t]];
      std::vector<std::uint8_t> jpeg(file.begin() + std::ptrdiff_t(strip.frame.offset), file.begin() + std::ptrdiff_t(strip.frame.offset + strip.frame.length));
      for (std::size_t k = 0; k < data[t].size(); ++k) {
        const ByteRange& m = strip.scanMarkers[k];
        jpeg.insert(jpeg.end(), file.begin() + std::ptrdiff_t(m.offset), file.begin() + std::ptrdiff_t(m.offset + m.length));
        jpeg.insert(jpeg.end(), data[t][k].begin(), data[t][k].end());
      }
      jpeg.insert(jpeg.end(), {0xFF, 0xD9});
      const auto [w, h] = tile_size(t);
      int dw = 0, dh = 0, sub = 0, cs = 0;
      EXPECT_EQ(tjDecompressHeader3(decoder, jpeg.data(), jpeg.size(), &dw, &dh, &sub, &cs), 0) << "tile " << t << ": " << tjGetErrorStr2(decoder);
      EXPECT_EQ(dw, w);
      EXPECT_EQ(dh, h);
      if (dw != w || dh != h) continue;
      out[t].resize(std::size_t(w) * std::size_t(h) * 3);
      EXPECT_EQ(tjDecompress2(decoder, jpeg.data(), jpeg.size(), out[t].data(), w, w * 3, h, TJPF_RGB, 0), 0) << "tile " << t << ": " << tjGetErrorStr2(decoder);
    }
    tjDestroy(decoder);
    return out;
  }
  std::pair<int, int> tile_size(std::size_t t) const {
    const std::uint32_t x = std::uint32_t(t) % tex_.columns, y = std::uint32_t(t) / tex_.columns;
    return {int(std::min(tex_.tileWidth, tex_.width - x * tex_.tileWidth)), int(std::min(tex_.tileHeight, tex_.height - y * tex_.tileHeight))};
  }

  test::TempDir dir_;
  fs::path core_;
  tinygltf::Model model_;
  TiledTexture tex_;
  TileTables tables_;
  Pixels source_;
};

TEST_P(ProgressiveTilesOfScan, EveryTileDecodesFromTheStreamAloneAndEndsNearTheSource) {
  const ProgressiveTiles& p = *tex_.progressive;
  std::size_t filled = 0;
  const auto tiles = tiles_after(p.stepCount, &filled);
  EXPECT_EQ(filled + p.headerLength, p.byteLength) << "the steps' scans fill the file after its header";
  // Every tile at its last step against the source.
  double squared = 0;
  std::size_t texels = 0, streamed = 0;
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    if (tiles[t].empty()) continue;
    ++streamed;
    const std::uint32_t x = std::uint32_t(t) % tex_.columns, y = std::uint32_t(t) / tex_.columns;
    const auto [w, h] = tile_size(t);
    const int c = source_.channels;
    for (int yy = 0; yy < h; ++yy)
      for (int xx = 0; xx < w; ++xx) {
        const std::size_t s = ((std::size_t(y) * tex_.tileHeight + std::size_t(yy)) * std::size_t(source_.width) + x * tex_.tileWidth + std::size_t(xx)) * std::size_t(c);
        for (int k = 0; k < 3; ++k) {
          const double d = double(source_.data[s + std::size_t(std::min(k, c - 1))]) - tiles[t][(std::size_t(yy) * std::size_t(w) + std::size_t(xx)) * 3 + std::size_t(k)];
          squared += d * d;
        }
        ++texels;
      }
  }
  EXPECT_GT(streamed, tex_.tileCount() / 2) << "most tiles are in the stream";
  const double psnr = 10 * std::log10(255.0 * 255.0 * 3 * double(texels) / squared);
  EXPECT_GT(psnr, 44) << "the whole stream is the texture at quality 100, or a JPEG source's own quantisation";
}

TEST_P(ProgressiveTilesOfScan, AtEveryCutTheTextureIsAtLeastAsGoodAsUniformQualityAtThoseBytes) {
  const RateDistortionTables& rd = *tables_.rd;
  const ProgressiveTables& pt = *tables_.progressive;
  const std::size_t tiles = tex_.tileCount(), scans = tex_.progressive->scans;
  double fallback = 0;
  for (float e : rd.fallbackDistortions) fallback += e;
  // Uniform quality: (bytes, log error) at every ladder step, the fallback at 0 bytes; log-linear between.
  std::vector<std::pair<double, double>> uniform{{0.0, std::log(fallback)}};
  for (std::size_t k = 0; k < tex_.qualities.size(); ++k) {
    double bytes = 0, error = 0;
    for (std::size_t t = 0; t < tiles; ++t)
      if (tables_.used[t]) bytes += tables_.size(k, t, tiles), error += rd.distortions[k * tiles + t];
    uniform.push_back({bytes, std::log(error)});
  }
  auto uniform_at = [&](double bytes) {
    for (std::size_t k = 1; k < uniform.size(); ++k)
      if (bytes <= uniform[k].first) {
        const double f = (bytes - uniform[k - 1].first) / (uniform[k].first - uniform[k - 1].first);
        return uniform[k - 1].second + f * (uniform[k].second - uniform[k - 1].second);
      }
    return uniform.back().second;
  };
  // The stream, step by step; just before a step ends the texture is still as the step before left it,
  // so each step is judged at both ends.
  std::vector<double> now(rd.fallbackDistortions.begin(), rd.fallbackDistortions.end());
  std::vector<std::uint32_t> have(tiles, 0);
  double error = fallback, bytes = 0, worst = INFINITY, worst_at = 0;
  for (std::size_t i = 0; i < tex_.progressive->stepCount; ++i) {
    const std::size_t t = pt.steps[2 * i], n = pt.steps[2 * i + 1];
    for (std::size_t k = have[t]; k < n; ++k) bytes += pt.scanSizes[t * scans + k];
    have[t] = std::uint32_t(n);
    for (const double e : {error, error - (now[t] - pt.stepDistortions[i])}) {
      const double margin_db = 10 / std::log(10.0) * (uniform_at(bytes) - std::log(e));
      if (margin_db < worst) worst = margin_db, worst_at = bytes;
      error = e;
    }
    now[t] = pt.stepDistortions[i];
  }
  std::printf("least margin over uniform quality: %+.2f dB at %.0f bytes\n", worst, worst_at);
  EXPECT_GT(worst, -0.05) << "dB against uniform quality at " << worst_at << " bytes";
}

// A client that fetches only the tables its policy plans with still streams a bundle with progressive
// tiles (their tables, never fetched, are not read).
TEST_P(ProgressiveTilesOfScan, AClientOfTheLadderStreamsTheBundleAsBefore) {
  const auto transport = make_local_transport(core_.parent_path());
  StreamOptions options;
  options.timeLimit = 30;
  SilentProgress progress;
  const StreamResult r = stream_bundle(*transport, core_.filename().string(), options, progress);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_GT(r.texture.delivered, 0u);
}

// A host without Range support: every Range request is answered with the whole file, which the HTTP
// client notices and abandons (transport.h: rangeHonoured false).
class NoRangeTransport final : public Transport {
 public:
  explicit NoRangeTransport(std::unique_ptr<Transport> inner) : inner_(std::move(inner)) {}
  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected, bool give_up_early) override {
    if (!range) return inner_->fetch(uri, range, deadline, expected, give_up_early);
    FetchResult r;
    r.rangeHonoured = false;
    r.error = "range not honoured";
    return r;
  }
  double now() const override { return inner_->now(); }
  void wait(double seconds) override { inner_->wait(seconds); }
  std::string location(const std::string& uri) const override { return inner_->location(uri); }

 private:
  std::unique_ptr<Transport> inner_;
};

// The steps that arrived: the stream's first ones, in its order, by the deadline.
// Streams the bundle at its fallback level with the progressive policy over a constant link of `rate`,
// with a time limit that leaves the texture about half of the time the whole stream would take.
StreamResult stream_half(const fs::path& core, const ProgressiveTiles& p, bool ranges, double& limit) {
  const double rate = double(p.byteLength) / 4;
  auto run = [&](double seconds) {
    auto trace = make_trace_transport(core.parent_path(), BandwidthTrace::constant(rate), 0, 0.02);
    std::unique_ptr<Transport> transport = ranges ? std::move(trace) : std::make_unique<NoRangeTransport>(std::move(trace));
    StreamOptions options;
    options.timeLimit = seconds;
    options.policy = SchedulePolicy::Progressive;
    options.level = std::size_t(read_extension(load_gltf(core)).fallbackLevel);
    SilentProgress progress;
    return stream_bundle(*transport, core.filename().string(), options, progress);
  };
  limit = run(60).meshSeconds + 2;  // the core's time on this link (a virtual clock: the same again), and half the stream
  return run(limit);
}

void expect_a_prefix_of_the_stream(const StreamResult& r, const ProgressiveTiles& p, const ProgressiveTables& pt, double limit) {
  EXPECT_EQ(r.texture.stepCount, p.stepCount);
  EXPECT_GT(r.texture.steps, 0u);
  EXPECT_LT(r.texture.steps, p.stepCount) << "the link was to be too slow for the whole stream";
  EXPECT_LE(r.report["total"]["seconds"].get<double>(), limit) << "the deadline, on the transport's clock";
  std::size_t i = 0;
  for (const TileEvent& e : r.texture.events) {
    if (!e.fault.empty()) continue;
    ASSERT_LT(i, p.stepCount);
    EXPECT_EQ(e.tile, pt.steps[2 * i]) << "step " << i;
    EXPECT_EQ(e.scans, pt.steps[2 * i + 1]) << "step " << i;
    ++i;
  }
  EXPECT_EQ(i, r.texture.steps) << "the steps that came are the stream's first, in its order";
}

TEST_P(ProgressiveTilesOfScan, TheProgressiveClientKeepsTheStreamsPrefixAtTheDeadline) {
  const ProgressiveTiles& p = *tex_.progressive;
  double limit = 0;
  const StreamResult r = stream_half(core_, p, true, limit);
  EXPECT_EQ(r.status, StreamStatus::Complete);
  EXPECT_EQ(r.report["texture"]["stream"], "range requests");
  expect_a_prefix_of_the_stream(r, p, *tables_.progressive, limit);
  // The client uses the time: its steps hold about what the link carried (runs are sized to end by the deadline).
  const double carried = double(p.byteLength) / 4 * r.texture.T0;
  EXPECT_GT(double(r.texture.bytes + p.headerLength), 0.85 * carried) << "of " << carried << " bytes the link carried in the texture's " << r.texture.T0 << " s";
  ASSERT_FALSE(HasFailure());
  // The written texture shows every tile as those steps left it (re-encoded once at the ladder's top).
  const auto expected = tiles_after(r.texture.steps);
  const auto image = buffer_view_bytes(r.received, r.received.images.at(0).bufferView);
  int w = 0, h = 0;
  const std::vector<std::uint8_t> written = decode_jpeg({image.data(), image.size()}, 3, w, h);
  ASSERT_EQ(std::uint32_t(w), tex_.width);
  ASSERT_EQ(std::uint32_t(h), tex_.height);
  double squared = 0, values = 0;
  for (std::size_t t = 0; t < expected.size(); ++t) {
    if (expected[t].empty()) continue;
    const std::uint32_t x = std::uint32_t(t) % tex_.columns, y = std::uint32_t(t) / tex_.columns;
    const auto [tw, th] = tile_size(t);
    for (int yy = 0; yy < th; ++yy)
      for (int xx = 0; xx < tw; ++xx)
        for (int k = 0; k < 3; ++k) {
          const std::size_t at = ((std::size_t(y) * tex_.tileHeight + std::size_t(yy)) * std::size_t(w) + x * tex_.tileWidth + std::size_t(xx)) * 3 + std::size_t(k);
          const double d = double(written[at]) - expected[t][(std::size_t(yy) * std::size_t(tw) + std::size_t(xx)) * 3 + std::size_t(k)];
          squared += d * d, ++values;
        }
  }
  ASSERT_GT(values, 0);
  EXPECT_GT(10 * std::log10(255.0 * 255.0 * values / std::max(squared, 1e-9)), 38) << "the delivered tiles, written, against the stream's own pixels";
}

TEST_P(ProgressiveTilesOfScan, AHostWithoutRangeRequestsGivesTheProgressiveClientThePrefixOfOnePlainRequest) {
  const ProgressiveTiles& p = *tex_.progressive;
  double limit = 0;
  const StreamResult r = stream_half(core_, p, false, limit);
  EXPECT_EQ(r.status, StreamStatus::Complete);
  EXPECT_EQ(r.report["texture"]["stream"], "range refused: one plain request");
  expect_a_prefix_of_the_stream(r, p, *tables_.progressive, limit);
}

INSTANTIATE_TEST_SUITE_P(Scans, ProgressiveTilesOfScan, testing::Values("smithsonian_usnm_1145291/usnm_1145291.obj", "danish_statue_maria/Maria.obj"),
                         [](const auto& param_info) { return fs::path(param_info.param).stem().string(); });

}  // namespace
}  // namespace texmesh
