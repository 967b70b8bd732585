// The streaming session on a real scan's bundle, on deterministic links: the deadline covers mesh and
// texture, the level follows the link, nothing that arrived is lost when the source fails or the user
// stops, only the reached level's table rows are fetched, and the written texture keeps the quality of
// the tiles that arrived.
#include <gtest/gtest.h>

#include <cmath>

#include "../../converter/test/test_files.h"
#include "scan_bundles.h"
#include "stream_test_support.h"
#include "texmesh/accessor_data.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/progress.h"
#include "texmesh/stream_session.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/tile_tables.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;
using test::WrappedTransport;
using test::psnr;

// Maria's bundle as convert_scans makes it (default options), streamed by every test here.
class StreamSession : public testing::Test {
 protected:
  void SetUp() override {
    TEXMESH_REQUIRE_SHARED_DATA();
    TEXMESH_REQUIRE_SCAN_BUNDLE(core_);
  }

  StreamResult stream_at(double rate, double limit, StreamOptions o = {}) {
    auto transport = make_trace_transport(core_.parent_path(), BandwidthTrace::constant(rate), 0, 0.01);
    o.timeLimit = limit;
    SilentProgress quiet;
    return stream_bundle(*transport, core_.filename().string(), o, quiet);
  }

  const fs::path core_ = test::scan_bundles() / "Maria-gltf" / "Maria.gltf";
};

std::uint32_t triangles(const tinygltf::Model& m) {
  std::uint32_t n = 0;
  for (const auto& p : m.meshes.at(0).primitives) n += std::uint32_t(m.accessors.at(std::size_t(p.indices)).count / 3);
  return n;
}

// Fails every request after the first `good` ones, as a server that went away would.
class FailingTransport final : public WrappedTransport {
 public:
  FailingTransport(std::unique_ptr<Transport> inner, int good) : WrappedTransport(std::move(inner)), good_(good) {}
  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected, bool early) override {
    if (good_-- > 0) return inner_->fetch(uri, range, deadline, expected, early);
    FetchResult r;
    r.error = "connection refused";
    return r;
  }

 private:
  int good_;
};

TEST_F(StreamSession, TheDeadlineCoversMeshAndTextureAndTheLevelFollowsTheLink) {
  // A rate at which the core mesh fits in 10 s but its fallback image does not.
  const fs::path dir = core_.parent_path();
  const double mesh_core = double(fs::file_size(core_) + fs::file_size(dir / "Maria.bin") + fs::file_size(dir / "Maria.lod0.indices.bin"));
  const StreamResult crawl = stream_at((mesh_core + 0.5 * double(fs::file_size(dir / "Maria_occlusion.jpg"))) / 9, 10);
  const StreamResult slow = stream_at(50e3, 10);
  const StreamResult fast = stream_at(2e6, 10);
  for (const StreamResult* r : {&crawl, &slow, &fast}) {
    EXPECT_EQ(r->status, StreamStatus::Complete);
    EXPECT_LE(r->report["total"]["seconds"].get<double>(), 10.0 + 1e-9);
    EXPECT_EQ(triangles(r->received), read_extension(load_gltf(core_)).levels[r->level].triangleCount);
  }
  // The crawling link brings the core mesh but not its fallback image by the deadline: the image is given
  // up early and the time goes to the mesh instead. At 50 KB/s the finest level (700 KB of blocks) cannot come within half of what
  // the core left; at 2 MB/s it does.
  EXPECT_LT(crawl.level, crawl.wantedLevel);
  EXPECT_EQ(crawl.received.images.size(), 1u);
  ASSERT_FALSE(crawl.problems.empty());
  EXPECT_NE(crawl.problems.front().find("fallback image"), std::string::npos) << crawl.problems.front();
  EXPECT_LT(slow.level, slow.wantedLevel);
  EXPECT_EQ(fast.level, fast.wantedLevel);
  EXPECT_GT(slow.texture.delivered, 0u) << "the texture keeps its share of the time";
}

TEST_F(StreamSession, OnlyTheReachedLevelsTableRowsAreFetched) {
  const StreamResult r = stream_at(2e6, 10);
  const auto& tables = r.report["tables"];
  EXPECT_TRUE(tables["byRange"].get<bool>());
  EXPECT_LT(tables["bytes"].get<std::uint64_t>(), tables["of"].get<std::uint64_t>() / 2);
}

TEST_F(StreamSession, ASourceThatFailsAfterTheCoreStillGivesTheCoreModel) {
  const StreamingExtension ext = read_extension(load_gltf(core_));
  // The core is the .gltf, the core buffer, the fallback texture and the fallback level's two files.
  auto transport = std::make_unique<FailingTransport>(make_trace_transport(core_.parent_path(), BandwidthTrace::constant(1e6), 0, 0.01), 5);
  StreamOptions o;
  o.timeLimit = 10;
  SilentProgress quiet;
  const StreamResult r = stream_bundle(*transport, core_.filename().string(), o, quiet);
  EXPECT_EQ(r.status, StreamStatus::SourceFailed);
  EXPECT_EQ(r.level, std::size_t(ext.fallbackLevel));
  EXPECT_EQ(triangles(r.received), ext.levels[std::size_t(ext.fallbackLevel)].triangleCount);
  EXPECT_FALSE(r.problems.empty());
  EXPECT_EQ(r.received.images.size(), 1u);
}

// Answers every request for the tables buffer with bytes of `fill`, as a server that garbled them would.
class GarblingTablesTransport final : public WrappedTransport {
 public:
  GarblingTablesTransport(std::unique_ptr<Transport> inner, std::uint8_t fill) : WrappedTransport(std::move(inner)), fill_(fill) {}
  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected, bool early) override {
    FetchResult r = inner_->fetch(uri, range, deadline, expected, early);
    if (uri.ends_with(".tables.bin")) std::fill(r.bytes.begin(), r.bytes.end(), fill_);
    return r;
  }

 private:
  std::uint8_t fill_;
};

// Choices past the ladder were used as indices (a read after free, found by stream_response_fuzz): now
// the tables are refused, the texture stays at the fallback, and the mesh that arrived is kept.
TEST_F(StreamSession, GarbledTablesLeaveTheFallbackTextureAndKeepTheMesh) {
  for (const SchedulePolicy policy : {SchedulePolicy::RateDistortion, SchedulePolicy::Deadline}) {
    auto transport = std::make_unique<GarblingTablesTransport>(make_trace_transport(core_.parent_path(), BandwidthTrace::constant(1e6), 0, 0.01), 200);
    StreamOptions o;
    o.timeLimit = 10;
    o.policy = policy;
    SilentProgress quiet;
    const StreamResult r = stream_bundle(*transport, core_.filename().string(), o, quiet);
    EXPECT_EQ(r.texture.delivered, 0u);
    EXPECT_EQ(r.received.images.size(), 1u);
    EXPECT_GT(r.level, 0u) << "the levels arrived before the tables";
    ASSERT_FALSE(r.problems.empty());
    EXPECT_NE(r.problems.front().find("past the ladder"), std::string::npos) << r.problems.front();
  }
}

TEST_F(StreamSession, ASourceThatFailsBeforeTheCoreIsAnError) {
  auto transport = std::make_unique<FailingTransport>(make_trace_transport(core_.parent_path(), BandwidthTrace::constant(1e6), 0, 0.01), 2);
  StreamOptions o;
  SilentProgress quiet;
  EXPECT_THROW(stream_bundle(*transport, core_.filename().string(), o, quiet), UserError);
}

TEST_F(StreamSession, StoppingMidTransferKeepsWhatArrived) {
  int polls = 0;
  StreamOptions o;
  o.cancelled = [&polls] { return ++polls > 60; };
  const StreamResult r = stream_at(200e3, 20, o);
  EXPECT_EQ(r.status, StreamStatus::Interrupted);
  EXPECT_GT(r.texture.delivered, 0u);
  EXPECT_LT(r.texture.delivered, r.texture.delivered + r.texture.dropped + 1);
  EXPECT_EQ(triangles(r.received), read_extension(load_gltf(core_)).levels[r.level].triangleCount);
}

TEST_F(StreamSession, TheWrittenTextureKeepsTheQualityOfTheTilesThatArrived) {
  // A link that brings every tile, at mixed qualities.
  const StreamResult r = stream_at(120e3, 12);
  ASSERT_GT(r.texture.delivered, 100u);
  const tinygltf::Model bundle = load_gltf(core_);
  const StreamingExtension ext = read_extension(bundle);
  const TiledTexture& tex = ext.textures.at(0);
  auto tile_pixels = [&](std::uint32_t t, int q) {
    const TileRect rect = tile_rect(tex, t);
    const auto jpeg = splice_jpeg_tables(test::file_bytes(core_.parent_path() / expand_uri_template(tex.jpegTablesUri, q)),
                                         test::file_bytes(core_.parent_path() / expand_uri_template(tex.tileUri, q, rect.column, rect.row)));
    int w = 0, h = 0;
    return decode_jpeg(jpeg, 3, w, h);
  };
  std::map<std::uint32_t, int> delivered;
  for (const TileEvent& e : r.texture.events)
    if (e.fault.empty() && !e.cancelled) delivered[e.tile] = std::max(delivered[e.tile], e.quality);
  // What the client assembled, what it wrote, and the best the bundle holds, over the delivered tiles.
  const auto image = buffer_view_bytes(r.received, r.received.images.at(0).bufferView);
  int w = 0, h = 0;
  const std::vector<std::uint8_t> written = decode_jpeg({image.data(), image.size()}, 3, w, h);
  ASSERT_EQ(std::uint32_t(w), tex.width);
  std::vector<std::uint8_t> assembled, out, best;
  for (const auto& [t, q] : delivered) {
    const TileRect rect = tile_rect(tex, t);
    const auto got = tile_pixels(t, q);
    const auto top = tile_pixels(t, tex.qualities.back());
    assembled.insert(assembled.end(), got.begin(), got.end());
    best.insert(best.end(), top.begin(), top.end());
    for (std::uint32_t y = 0; y < rect.height; ++y) {
      const auto row = written.begin() + std::ptrdiff_t((std::size_t(rect.y0 + y) * tex.width + rect.x0) * 3);
      out.insert(out.end(), row, row + std::ptrdiff_t(rect.width * 3));
    }
  }
  const double assembled_db = psnr(assembled, best), written_db = psnr(out, best);
  RecordProperty("assembled_db", std::to_string(assembled_db));
  RecordProperty("written_db", std::to_string(written_db));
  EXPECT_GE(written_db, assembled_db - 0.3) << "assembled " << assembled_db << " dB, written " << written_db << " dB";
}

}  // namespace
}  // namespace texmesh
