// A scan's other material maps (the Smithsonian GLB has a normal and an occlusion map) reach the core
// reduced, look like their source, and survive streaming; one that does not arrive is left out.
#include <gtest/gtest.h>

#include <cmath>

#include "../../converter/test/test_files.h"
#include "scan_bundles.h"
#include "stream_test_support.h"
#include "texmesh/convert.h"
#include "texmesh/gltf_file.h"
#include "texmesh/gltf_reader.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/stream_session.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;
using test::psnr;

// convert_scans converts the scan with the default options.
const int kMapSize = TileOptions{}.mapSize;

fs::path smithsonian_glb() { return test::shared_data() / "meshes/smithsonian_usnm_1145291/USNM_1145291-150k-2048-medium-100k-2048_draco.glb"; }

// The Smithsonian GLB's bundle as convert_scans makes it.
class MaterialMaps : public testing::Test {
 protected:
  void SetUp() override {
    TEXMESH_REQUIRE_SHARED_DATA();
    TEXMESH_REQUIRE_SCAN_BUNDLE(core_);
  }

  const fs::path core_ = test::scan_bundles() / "from-glb" / smithsonian_glb().stem() / (smithsonian_glb().stem().string() + ".gltf");
  test::TempDir dir_;
};

TEST_F(MaterialMaps, TheCoreCarriesTheScansMapsReducedAndFaithful) {
  const tinygltf::Model core = load_gltf(core_);
  ASSERT_EQ(core.materials.size(), 1u);
  const tinygltf::Material& m = core.materials[0];
  // The source: its maps as the reader hands them over (embedded JPEGs written out).
  SilentProgress quiet;
  const Scan scan = read_gltf(smithsonian_glb(), {}, quiet, dir_.path() / "source-images");
  ASSERT_EQ(scan.mapImages.size(), 2u);
  for (const auto& [slot, source] : {std::pair{m.normalTexture.index, scan.materials[0].normalTexture}, {m.occlusionTexture.index, scan.materials[0].occlusionTexture}}) {
    ASSERT_GE(slot, 0);
    ASSERT_GE(source, 0);
    const tinygltf::Image& image = core.images.at(std::size_t(core.textures.at(std::size_t(slot)).source));
    EXPECT_EQ(image.uri.rfind("maps/", 0), 0u) << image.uri;
    int w = 0, h = 0;
    const Pixels want = resize_to_fit(load_pixels(scan.mapImages[std::size_t(source)]), kMapSize);
    const std::vector<std::uint8_t> got = decode_jpeg(test::file_bytes(core_.parent_path() / image.uri), want.channels, w, h);
    EXPECT_EQ(std::max(w, h), kMapSize) << image.uri;
    ASSERT_EQ(w, want.width);
    ASSERT_EQ(h, want.height);
    EXPECT_GT(psnr(got, want.data), 30.0) << image.uri;  // a normal map at JPEG q90, full chroma: 31 dB
  }
  // The base colour stays the tiled texture's fallback, and no map is a tiled texture.
  EXPECT_EQ(core.textures.at(std::size_t(m.pbrMetallicRoughness.baseColorTexture.index)).source, 0);
}

// Passes every request to the bundle's folder but those for the maps, which fail as a server's 404 would.
class NoMapsTransport final : public test::WrappedTransport {
 public:
  explicit NoMapsTransport(const fs::path& folder) : WrappedTransport(make_trace_transport(folder, BandwidthTrace::constant(2e6), 0, 0.01)) {}
  FetchResult fetch(const std::string& uri, std::optional<ByteRange> range, double deadline, std::uint64_t expected, bool early) override {
    if (uri.rfind("maps/", 0) != 0) return inner_->fetch(uri, range, deadline, expected, early);
    FetchResult r;
    r.error = "HTTP 404";
    return r;
  }
};

TEST_F(MaterialMaps, AStreamKeepsTheMapsAndLeavesOutOneThatDoesNotArrive) {
  const tinygltf::Model core = load_gltf(core_);
  StreamOptions o;
  o.timeLimit = 10;
  SilentProgress quiet;
  auto transport = make_trace_transport(core_.parent_path(), BandwidthTrace::constant(2e6), 0, 0.01);
  const StreamResult kept = stream_bundle(*transport, core_.filename().string(), o, quiet);
  const tinygltf::Material& m = kept.received.materials.at(0);
  ASSERT_GE(m.normalTexture.index, 0);
  ASSERT_GE(m.occlusionTexture.index, 0);
  const int normal_image = kept.received.textures.at(std::size_t(m.normalTexture.index)).source;
  const tinygltf::BufferView& view = kept.received.bufferViews.at(std::size_t(kept.received.images.at(std::size_t(normal_image)).bufferView));
  const auto* first = kept.received.buffers.at(0).data.data() + view.byteOffset;
  const std::string uri = core.images.at(std::size_t(core.textures.at(std::size_t(core.materials[0].normalTexture.index)).source)).uri;
  EXPECT_EQ(std::vector<std::uint8_t>(first, first + view.byteLength), test::file_bytes(core_.parent_path() / uri)) << "the map arrives as stored";

  NoMapsTransport failing(core_.parent_path());
  const StreamResult without = stream_bundle(failing, core_.filename().string(), o, quiet);
  const tinygltf::Material& w = without.received.materials.at(0);
  EXPECT_EQ(w.normalTexture.index, -1) << "a placeholder normal map would be a wrong one";
  EXPECT_EQ(w.occlusionTexture.index, -1);
  EXPECT_GE(w.pbrMetallicRoughness.baseColorTexture.index, 0);
  std::size_t map_problems = 0;
  for (const std::string& p : without.problems) map_problems += p.find("material map") != std::string::npos && p.find("(left out)") != std::string::npos;
  EXPECT_EQ(map_problems, 2u);
}

TEST_F(MaterialMaps, MapSizeZeroLeavesThemOutWithANotice) {
  test::RecordingProgress progress;
  ConvertOptions options;
  options.input = smithsonian_glb();
  options.outputDir = dir_.path() / "no-maps";
  options.tiles.mapSize = 0;
  options.lod.targets = {0.5};
  const tinygltf::Model core = load_gltf(convert(options, progress).coreFile);
  EXPECT_EQ(core.images.size(), 1u);
  EXPECT_EQ(core.materials.at(0).normalTexture.index, -1);
  EXPECT_EQ(core.materials.at(0).occlusionTexture.index, -1);
  EXPECT_FALSE(fs::exists(dir_.path() / "no-maps" / "maps"));
  EXPECT_TRUE(progress.said("material map image(s) left out (tiles.mapSize is 0)"));
}

}  // namespace
}  // namespace texmesh
