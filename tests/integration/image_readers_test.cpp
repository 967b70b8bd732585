// The converter reads JPEG through TurboJPEG and PNG through libpng, and leaves every other format to
// OpenImageIO (converter/src/other_image_formats.h). Whatever reads a file, the pixels must be the
// ones OpenImageIO gives: on the shared scans' textures and on PNGs of every colour type, depth and
// interlacing a scan may carry.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>

#include "../../converter/src/other_image_formats.h"
#include "../../converter/test/test_files.h"
#include "texmesh/image_io.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;

void expect_same_as_openimageio(const fs::path& file) {
  const TextureImage ours = probe_image(file, "test", 0);
  const TextureImage theirs = probe_other_image(file);
  EXPECT_EQ(ours.width, theirs.width) << file;
  EXPECT_EQ(ours.height, theirs.height) << file;
  EXPECT_EQ(ours.channels, theirs.channels) << file;
  EXPECT_EQ(ours.bitsPerChannel, theirs.bitsPerChannel) << file;
  const Pixels a = load_pixels(ours), b = load_other_image(theirs);
  ASSERT_EQ(a.data.size(), b.data.size()) << file;
  std::size_t differ = 0, worst = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const std::size_t d = std::size_t(std::abs(int(a.data[i]) - int(b.data[i])));
    differ += d != 0;
    worst = std::max(worst, d);
  }
  EXPECT_EQ(differ, 0u) << file << ": " << differ << " of " << a.data.size() << " samples differ, by up to " << worst;
}

TEST(ImageReaders, SharedScanTexturesReadAsOpenImageIOReadsThem) {
  TEXMESH_REQUIRE_SHARED_DATA();
  int seen = 0;
  for (const auto& entry : fs::recursive_directory_iterator(test::shared_data() / "meshes")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") continue;
    expect_same_as_openimageio(entry.path());
    ++seen;
  }
  EXPECT_GE(seen, 2) << "the shared scans carry PNG and JPEG textures";
}

// A PNG written with libpng itself, so every colour type and depth can be made (OpenImageIO writes
// neither palettes nor depths below 8).
void write_raw_png(const fs::path& p, int w, int h, int color_type, int depth, bool interlaced, bool transparency) {
  std::FILE* f = std::fopen(p.c_str(), "wb");
  ASSERT_TRUE(f);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), depth, color_type, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  const int samples = color_type == PNG_COLOR_TYPE_RGB ? 3 : color_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4 : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2 : 1;
  if (color_type == PNG_COLOR_TYPE_PALETTE) {
    std::vector<png_color> palette(std::size_t(1) << depth);
    for (std::size_t i = 0; i < palette.size(); ++i) palette[i] = {png_byte(i * 37), png_byte(255 - i * 11), png_byte(i * 5)};
    png_set_PLTE(png, info, palette.data(), int(palette.size()));
    if (transparency) {
      std::vector<png_byte> alpha(palette.size());
      for (std::size_t i = 0; i < alpha.size(); ++i) alpha[i] = png_byte(255 - i * 13);
      png_set_tRNS(png, info, alpha.data(), int(alpha.size()), nullptr);
    }
  } else if (transparency) {
    png_color_16 key{};
    key.gray = 1;
    png_set_tRNS(png, info, nullptr, 0, &key);
  }
  png_write_info(png, info);
  if (interlaced) png_set_interlace_handling(png);
  const std::size_t row_bytes = (std::size_t(w) * std::size_t(samples) * std::size_t(depth) + 7) / 8;
  std::vector<png_byte> row(row_bytes);
  const int passes = interlaced ? 7 : 1;
  for (int pass = 0; pass < passes; ++pass)
    for (int y = 0; y < h; ++y) {
      for (std::size_t i = 0; i < row_bytes; ++i) row[i] = png_byte((i * 31 + std::size_t(y) * 17) ^ (i >> 3));
      png_write_row(png, row.data());
    }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(ImageReaders, EveryPngColourTypeAndDepthReadsAsOpenImageIOReadsIt) {
  test::TempDir dir;
  struct Kind {
    int color_type, depth;
    bool transparency;
  };
  const Kind kinds[] = {{PNG_COLOR_TYPE_GRAY, 1, false},       {PNG_COLOR_TYPE_GRAY, 4, false},     {PNG_COLOR_TYPE_GRAY, 8, true},
                        {PNG_COLOR_TYPE_GRAY, 16, false},      {PNG_COLOR_TYPE_GRAY_ALPHA, 8, false}, {PNG_COLOR_TYPE_GRAY_ALPHA, 16, false},
                        {PNG_COLOR_TYPE_RGB, 8, false},        {PNG_COLOR_TYPE_RGB, 16, false},     {PNG_COLOR_TYPE_RGB_ALPHA, 8, false},
                        {PNG_COLOR_TYPE_RGB_ALPHA, 16, false}, {PNG_COLOR_TYPE_PALETTE, 2, false},  {PNG_COLOR_TYPE_PALETTE, 8, true}};
  int n = 0;
  for (const Kind& k : kinds)
    for (bool interlaced : {false, true}) {
      const fs::path p = dir.path() / ("kind" + std::to_string(n++) + ".png");
      write_raw_png(p, 37, 23, k.color_type, k.depth, interlaced, k.transparency);
      SCOPED_TRACE("colour type " + std::to_string(k.color_type) + ", " + std::to_string(k.depth) + " bits" + (interlaced ? ", interlaced" : "") +
                   (k.transparency ? ", tRNS" : ""));
      expect_same_as_openimageio(p);
    }
}

// What the converter writes (tile previews) reads back exactly, through both readers.
TEST(ImageReaders, WrittenPngReadsBackExactly) {
  test::TempDir dir;
  for (int channels = 1; channels <= 4; ++channels) {
    Pixels px{19, 7, channels, {}};
    for (std::size_t i = 0; i < std::size_t(19 * 7 * channels); ++i) px.data.push_back(std::uint8_t(i * 7 + 3));
    const fs::path p = dir.path() / ("written" + std::to_string(channels) + ".png");
    write_png(p, px);
    EXPECT_EQ(load_pixels(probe_image(p, "test", 0)).data, px.data) << channels << " channels";
    expect_same_as_openimageio(p);
  }
  EXPECT_THROW(write_png(dir.path() / "no-such-folder" / "x.png", Pixels{1, 1, 3, {1, 2, 3}}), UserError);
}

}  // namespace
}  // namespace texmesh
