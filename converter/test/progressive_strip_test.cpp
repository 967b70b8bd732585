// The strip's tiles (progressive_strip.h) are real progressive JPEGs: every prefix of a tile's scans, cut
// from the strip, decodes to exactly what the same prefix of libjpeg's own encoding of that tile alone
// (no strip, no restarts, tables of its own) decodes to.
#include "progressive_strip.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "texmesh/jpeg_codec.h"

namespace texmesh {
namespace {

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> px;
  const std::uint8_t* at(int x, int y) const { return px.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels); }
};

// Gradients, edges and noise: every scan has something to code.
Image pattern(int width, int height, int channels) {
  Image im{width, height, channels, std::vector<std::uint8_t>(std::size_t(width * height * channels))};
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> noise(-20, 20);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) {
        const int v = (x * (c + 1) * 3 + y * 2) % 256 + ((x / 9 + y / 13) % 2) * 60 + noise(rng);
        im.px[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) + std::size_t(c)] = std::uint8_t(std::clamp(v, 0, 255));
      }
  return im;
}

// libjpeg's progressive encoding of one w x h block on its own, as the strip codes it but without it.
std::vector<std::uint8_t> encode_alone(const std::uint8_t* origin, int w, int h, int pitch, int channels, const StripCoding& coding) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = JDIMENSION(w);
  c.image_height = JDIMENSION(h);
  c.input_components = channels;
  c.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, coding.quality, TRUE);
  if (channels == 3 && coding.fullChroma) c.comp_info[0].h_samp_factor = c.comp_info[0].v_samp_factor = 1;
  const std::vector<jpeg_scan_info> script = strip_script(coding, channels);
  c.scan_info = script.data();
  c.num_scans = int(script.size());
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(origin + std::size_t(c.next_scanline) * std::size_t(pitch));
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  std::vector<std::uint8_t> bytes(out, out + size);
  jpeg_destroy_compress(&c);
  std::free(out);
  return bytes;
}

// The file's first `scans` scans, ended with EOI.
std::vector<std::uint8_t> first_scans(const std::vector<std::uint8_t>& j, std::size_t scans) {
  std::size_t at = 2, seen = 0;
  while (seen < scans) {
    const std::uint8_t m = j.at(at + 1);
    at += 2 + (std::size_t(j.at(at + 2)) << 8 | j.at(at + 3));
    if (m != 0xDA) continue;
    while (!(j.at(at) == 0xFF && j.at(at + 1) != 0x00)) ++at;
    ++seen;
  }
  std::vector<std::uint8_t> out(j.begin(), j.begin() + std::ptrdiff_t(at));
  out.insert(out.end(), {0xFF, 0xD9});
  return out;
}

std::vector<std::uint8_t> decoded(const std::vector<std::uint8_t>& jpeg, int channels, int w, int h) {
  int dw = 0, dh = 0;
  std::vector<std::uint8_t> px = decode_jpeg(jpeg, channels, dw, dh);
  EXPECT_EQ(dw, w);
  EXPECT_EQ(dh, h);
  return px;
}

void expect_prefixes_as_alone(int channels, int tile_w, int tile_h, const StripCoding& coding) {
  const int columns = 2, rows = 2;
  const Image im = pattern(tile_w * columns, tile_h * rows, channels);
  std::vector<const std::uint8_t*> tiles;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) tiles.push_back(im.at(c * tile_w, r * tile_h));
  const int pitch = im.width * channels;
  const ProgressiveStrip strip = encode_progressive_strip(tiles, tile_w, tile_h, pitch, channels, coding);
  ASSERT_EQ(strip.data.size(), tiles.size());
  ASSERT_GT(strip.scanMarkers.size(), 2u);
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    const std::vector<std::uint8_t> alone = encode_alone(tiles[t], tile_w, tile_h, pitch, channels, coding);
    ASSERT_EQ(strip.data[t].size(), strip.scanMarkers.size());
    for (std::size_t k = 1; k <= strip.scanMarkers.size(); ++k) {
      EXPECT_EQ(decoded(progressive_prefix(strip, t, k), channels, tile_w, tile_h), decoded(first_scans(alone, k), channels, tile_w, tile_h))
          << "tile " << t << ", " << k << " scans";
    }
  }
}

TEST(ProgressiveStrip, EveryPrefixOfEveryTileDecodesAsTheTileAlone) {
  expect_prefixes_as_alone(3, 48, 32, {90, {}, {}, false});  // 4:2:0: a luma scan is 6 restart intervals a tile
}

TEST(ProgressiveStrip, HoldsForFullChromaBitPlanesLibjpegsScriptAndGrey) {
  expect_prefixes_as_alone(3, 32, 16, {100, {}, bit_plane_script(3, 7), true});
  expect_prefixes_as_alone(1, 16, 48, {75, {}, bit_plane_script(1, 5), false});
  expect_prefixes_as_alone(3, 32, 32, {95, {}, libjpeg_simple_script(3), false});
  expect_prefixes_as_alone(1, 16, 16, {95, {}, {}, false});
}

// The stream's script (the default) ends where libjpeg's does: once every scan is in, the same quantised
// coefficients, so the same pixels.
TEST(ProgressiveStrip, TheStreamsScriptEndsAsLibjpegsDoes) {
  for (int channels : {1, 3}) {
    const Image im = pattern(64, 64, channels);
    const int pitch = 64 * channels;
    const ProgressiveStrip ours = encode_progressive_strip({im.px.data()}, 64, 64, pitch, channels, {90, {}, {}, false});
    const ProgressiveStrip libjpegs = encode_progressive_strip({im.px.data()}, 64, 64, pitch, channels, {90, {}, libjpeg_simple_script(channels), false});
    EXPECT_EQ(decoded(progressive_prefix(ours, 0, ours.scanMarkers.size()), channels, 64, 64),
              decoded(progressive_prefix(libjpegs, 0, libjpegs.scanMarkers.size()), channels, 64, 64))
        << channels << " channels";
    EXPECT_NE(ours.data, libjpegs.data) << channels << " channels: a script of its own";
  }
}

TEST(ProgressiveStrip, ASourcesQuantisationIsKept) {
  // A JPEG's tables read back and used again give the coding of that JPEG's quality.
  const Image im = pattern(32, 32, 3);
  const std::vector<std::uint8_t> source = encode_alone(im.px.data(), 32, 32, 96, 3, {37, {}, {}, false});
  const std::vector<QuantTable> tables = jpeg_quant_tables(source);
  ASSERT_EQ(tables.size(), 2u);
  const ProgressiveStrip by_tables = encode_progressive_strip({im.px.data()}, 32, 32, 96, 3, {100, tables, {}, false});
  const ProgressiveStrip by_quality = encode_progressive_strip({im.px.data()}, 32, 32, 96, 3, {37, {}, {}, false});
  EXPECT_EQ(by_tables.data, by_quality.data);
}

TEST(ProgressiveStrip, RefusesTilesThatAreNotWholeMcusUnlessAlone) {
  const Image im = pattern(24, 24, 3);
  const Image im2 = pattern(24, 48, 3);
  EXPECT_THROW(encode_progressive_strip({im2.at(0, 0), im2.at(0, 24)}, 24, 24, 72, 3, {90, {}, {}, false}), std::runtime_error);
  EXPECT_NO_THROW(encode_progressive_strip({im2.at(0, 0), im2.at(0, 24)}, 24, 24, 72, 3, {90, {}, {}, true}));
  // A tile on its own needs no restarts, so any size will do: an edge tile of a texture that is not whole tiles.
  const ProgressiveStrip odd = encode_progressive_strip({im.px.data()}, 21, 13, 72, 3, {90, {}, {}, false});
  const std::vector<std::uint8_t> alone = encode_alone(im.px.data(), 21, 13, 72, 3, {90, {}, {}, false});
  for (std::size_t k = 1; k <= odd.scanMarkers.size(); ++k) EXPECT_EQ(decoded(progressive_prefix(odd, 0, k), 3, 21, 13), decoded(first_scans(alone, k), 3, 21, 13));
}

}  // namespace
}  // namespace texmesh
