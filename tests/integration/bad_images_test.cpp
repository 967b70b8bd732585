// Textures users actually have: tiny, odd-sized, 16-bit, grey, CMYK, with alpha, corrupt, lying about
// their size. Each converts to a valid tiled bundle or fails with a clear error, as documented.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <fstream>

#include "../../converter/test/test_files.h"
#include "texmesh/convert.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/tile_addressing.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;

class Notices final : public Progress {
 public:
  void begin(std::string_view, std::uint64_t) override {}
  void advance(std::uint64_t) override {}
  void end() override {}
  void notice(std::string_view m) override { said += std::string(m) + "\n"; }
  std::string said;
};

// `value` gives each channel as stored (alpha unassociated: RGB is not multiplied by it).
void write_image(const fs::path& p, int w, int h, int channels, bool sixteen, const std::function<double(int, int, int)>& value) {
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out);
  const OIIO::TypeDesc type = sixteen ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(w, h, channels, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  std::vector<float> px(std::size_t(w) * std::size_t(h) * std::size_t(channels));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) px[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * std::size_t(channels) + std::size_t(c)] = float(value(x, y, c));
  ASSERT_TRUE(out->open(p.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  ASSERT_TRUE(out->close());
}

class BadImages : public testing::Test {
 protected:
  // A quad covering the whole texture, its material using `image` (opacity `d`).
  fs::path scan_with(const std::string& image, double d = 1.0) {
    dir_.write("m.mtl", "newmtl m\nd " + std::to_string(d) + "\nmap_Kd " + image + "\n");
    return dir_.write("s.obj", "mtllib m.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0.01 0.01\nvt 0.99 0.01\nvt 0.99 0.99\nvt 0.01 0.99\n"
                               "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n");
  }
  ConvertResult run(const fs::path& obj, bool drop_alpha = false) {
    ConvertOptions o;
    o.input = obj;
    o.outputDir = dir_.path() / ("out" + std::to_string(n_++));
    o.tiles.dropAlpha = drop_alpha;
    o.lod.targets = {};
    return convert(o, notices_);
  }
  TiledTexture tiled(const ConvertResult& r) { return read_extension(load_gltf(r.coreFile)).textures.at(0); }
  test::TempDir dir_;
  Notices notices_;
  int n_ = 0;
};

TEST_F(BadImages, OnePixel) {
  write_image(dir_.path() / "t.png", 1, 1, 3, false, [](int, int, int) { return 0.5; });
  const TiledTexture t = tiled(run(scan_with("t.png")));
  EXPECT_EQ(t.columns * t.rows, 1u);
  EXPECT_EQ(t.width, 1u);
}

TEST_F(BadImages, OddSizeTallAndNarrow) {
  write_image(dir_.path() / "t.png", 17, 4099, 3, false, [](int x, int y, int c) { return ((x + y + c) % 7) / 7.0; });
  const TiledTexture t = tiled(run(scan_with("t.png")));
  EXPECT_EQ(t.columns, 1u);
  EXPECT_EQ(t.rows, 16u);
  EXPECT_EQ(t.tileHeight % 16, 0u);
}

TEST_F(BadImages, SixteenBitAndGrey) {
  write_image(dir_.path() / "t16.png", 64, 48, 3, true, [](int x, int, int c) { return x / 64.0 * (c + 1) / 3.0; });
  EXPECT_EQ(tiled(run(scan_with("t16.png"))).width, 64u);
  write_image(dir_.path() / "grey.png", 64, 64, 1, false, [](int x, int y, int) { return (x ^ y) / 64.0; });
  EXPECT_EQ(tiled(run(scan_with("grey.png"))).height, 64u);
}

TEST_F(BadImages, CmykJpegIsReadAsRgb) {
  std::vector<unsigned char> cmyk(32 * 32 * 4, 60);
  tjhandle h = tjInitCompress();
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  ASSERT_EQ(tjCompress2(h, cmyk.data(), 32, 32 * 4, 32, TJPF_CMYK, &buf, &size, TJSAMP_444, 90, 0), 0);
  std::ofstream(dir_.path() / "cmyk.jpg", std::ios::binary).write(reinterpret_cast<const char*>(buf), std::streamsize(size));
  tjFree(buf);
  tjDestroy(h);
  EXPECT_EQ(tiled(run(scan_with("cmyk.jpg"))).width, 32u);
}

TEST_F(BadImages, AlphaIsDroppedWhenNothingShowsIt) {
  // Transparent only outside the quad's UVs (the outer texel ring): dropped with a notice.
  write_image(dir_.path() / "a.png", 128, 128, 4, false, [](int x, int y, int c) { return c < 3 ? 0.4 : (x == 0 || y == 0 ? 0.0 : 1.0); });
  run(scan_with("a.png", 0.5));
  EXPECT_NE(notices_.said.find("every one of the"), std::string::npos) << notices_.said;
  // Transparent where the UVs reach, but the material is opaque: viewers ignore alpha; dropped with a notice.
  write_image(dir_.path() / "b.png", 128, 128, 4, false, [](int x, int, int c) { return c < 3 ? 0.4 : (x < 64 ? 0.0 : 1.0); });
  run(scan_with("b.png", 1.0));
  EXPECT_NE(notices_.said.find("the materials using it are opaque"), std::string::npos) << notices_.said;
}

TEST_F(BadImages, AlphaThatABlendedMaterialShowsIsAnErrorUnlessDropped) {
  write_image(dir_.path() / "b.png", 128, 128, 4, false, [](int x, int, int c) { return c < 3 ? 0.4 : (x < 64 ? 0.0 : 1.0); });
  const fs::path obj = scan_with("b.png", 0.5);
  try {
    run(obj);
    FAIL() << "converted a blended texture with transparent texels silently";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(set tiles.dropAlpha to drop it anyway)"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(run(obj, true));
}

// glTF shows a texture's RGB as stored; alpha only blends or masks. An RGBA texture whose alpha is dropped
// (an opaque material, as the shared Maria scan has) must keep its stored RGB where alpha is partial or 0.
TEST_F(BadImages, StoredColourSurvivesAlpha) {
  const auto alpha = [](int x) { return x < 64 ? 0.0 : x < 96 ? 0.5 : 1.0; };
  write_image(dir_.path() / "straight.png", 128, 128, 4, false, [&](int x, int, int c) { return c == 3 ? alpha(x) : 0.2 + 0.3 * c; });
  const Pixels read = load_pixels(probe_image(dir_.path() / "straight.png", "m.mtl", 1));
  for (int x : {10, 80, 120})
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(read.data[std::size_t(x) * 4 + std::size_t(c)], (0.2 + 0.3 * c) * 255, 1) << "texel " << x << " channel " << c;

  const ConvertResult r = run(scan_with("straight.png", 1.0));
  const TiledTexture tex = tiled(r);
  const int q = tex.qualities.back();
  const auto tables = test::file_bytes(r.coreFile.parent_path() / expand_uri_template(tex.jpegTablesUri, q));
  for (std::uint32_t y = 0; y < tex.rows; ++y)
    for (std::uint32_t x = 0; x < tex.columns; ++x) {
      const auto tile = test::file_bytes(r.coreFile.parent_path() / expand_uri_template(tex.tileUri, q, x, y));
      int w = 0, h = 0;
      const auto px = decode_jpeg(splice_jpeg_tables(tables, tile), 3, w, h);
      double sum[3] = {0, 0, 0};
      for (std::size_t i = 0; i < px.size(); i += 3)
        for (int c = 0; c < 3; ++c) sum[c] += px[i + std::size_t(c)];
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(sum[c] / double(px.size() / 3), (0.2 + 0.3 * c) * 255, 3) << "tile " << x << "," << y << " channel " << c << " at q" << q;
    }
}

TEST_F(BadImages, CorruptAndLyingFilesAreErrors) {
  write_image(dir_.path() / "good.png", 64, 64, 3, false, [](int x, int, int) { return x / 64.0; });
  std::ifstream in(dir_.path() / "good.png", std::ios::binary);
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  dir_.write("truncated.png", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(run(scan_with("truncated.png")), InputError);
  // A JPEG cut in half decodes with its lower half grey and only a warning from libjpeg: an error here.
  write_image(dir_.path() / "good.jpg", 256, 256, 3, false, [](int x, int y, int c) { return ((x + y + c * 40) % 97) / 97.0; });
  std::ifstream jin(dir_.path() / "good.jpg", std::ios::binary);
  const std::string jpeg{std::istreambuf_iterator<char>(jin), std::istreambuf_iterator<char>()};
  dir_.write("cut.jpg", jpeg.substr(0, jpeg.size() / 2));
  try {
    run(scan_with("cut.jpg"));
    ADD_FAILURE() << "a JPEG cut in half converted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  // The same JPEG with its frame header claiming 16000x16000: refused from its size, before decoding
  // 256 megapixels of grey.
  std::string forged = jpeg;
  const std::size_t sof = forged.find("\xFF\xC0");
  ASSERT_NE(sof, std::string::npos);
  forged[sof + 5] = forged[sof + 7] = char(16000 >> 8);
  forged[sof + 6] = forged[sof + 8] = char(16000 & 0xFF);
  dir_.write("forged.jpg", forged);
  try {
    run(scan_with("forged.jpg"));
    ADD_FAILURE() << "a JPEG claiming 16000x16000 in " << forged.size() << " bytes converted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("16000x16000 pixels in " + std::to_string(forged.size()) + " bytes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lies about its size"), std::string::npos) << e.what();
  }
  dir_.write("huge.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x02\0\0\0\0\0\0\0", 33));
  EXPECT_THROW(run(scan_with("huge.png")), InputError);
  dir_.write("text.jpg", "not a jpeg");
  EXPECT_THROW(run(scan_with("text.jpg")), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_.path()), fs::directory_iterator()), 9) << "failed runs left no output";
}

// The size floor holds for the most compressible files there are: one flat colour, at the lowest JPEG
// quality (grey and 4:2:0 colour) and as a PNG.
TEST_F(BadImages, FlatImagesPassTheSizeFloor) {
  const int side = 4096;
  const std::vector<std::uint8_t> flat(std::size_t(side) * side * 3, 200);
  JpegEncoder encoder;
  for (int channels : {1, 3}) {
    const auto bytes = encoder.encode({flat.data(), side, side, side * channels, channels}, 1);
    const fs::path p = dir_.write("flat" + std::to_string(channels) + ".jpg", std::string(bytes.begin(), bytes.end()));
    EXPECT_EQ(probe_image(p, "m.mtl", 1).width, side) << bytes.size() << " bytes";
  }
  write_image(dir_.path() / "flat.png", side, side, 1, false, [](int, int, int) { return 0.5; });
  EXPECT_EQ(probe_image(dir_.path() / "flat.png", "m.mtl", 1).width, side) << fs::file_size(dir_.path() / "flat.png") << " bytes";
}

}  // namespace
}  // namespace texmesh
