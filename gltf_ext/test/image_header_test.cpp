#include "texmesh/image_header.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "texmesh/jpeg_codec.h"

namespace texmesh {
namespace {

const std::vector<std::uint8_t> kSof0 = {0xFF, 0xC0};

std::span<const std::uint8_t> span_of(const std::string& s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

TEST(ImageHeader, Png) {
  const std::string png("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x01\x00\0\0\x00\x80\x08\x06\0\0\0\0\0\0\0", 33);
  const auto h = read_image_header(span_of(png));
  ASSERT_TRUE(h);
  EXPECT_EQ(h->mimeType, "image/png");
  EXPECT_EQ(h->width, 256);
  EXPECT_EQ(h->height, 128);
  EXPECT_EQ(h->channels, 4);
  EXPECT_EQ(h->bitsPerChannel, 8);
  EXPECT_EQ(h->minimumFileBytes, 256u * 4 * 128 / 1032) << "deflate packs at most 1032 bytes into one";
}

TEST(ImageHeader, JpegAfterApplicationSegments) {
  // SOI, APP0 (length 16), SOF0 for 640x480 with 3 components.
  const std::vector<std::uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x10, 'J', 'F', 'I', 'F', 0, 1, 1, 0, 0, 1, 0, 1, 0, 0,
                                          0xFF, 0xC0, 0x00, 0x11, 0x08, 0x01, 0xE0, 0x02, 0x80, 0x03, 0x01, 0x22, 0x00,
                                          0x02, 0x11, 0x01, 0x03, 0x11, 0x01};
  const auto h = read_image_header(jpeg);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->mimeType, "image/jpeg");
  EXPECT_EQ(h->width, 640);
  EXPECT_EQ(h->height, 480);
  EXPECT_EQ(h->channels, 3);
  EXPECT_EQ(h->bitsPerChannel, 8);
  EXPECT_EQ(h->minimumFileBytes, 80u * 60 / 16) << "half a bit per 8x8 block at least";
  std::vector<std::uint8_t> arithmetic = jpeg;
  arithmetic[21] = 0xC9;
  EXPECT_EQ(read_image_header(arithmetic)->minimumFileBytes, 0u) << "arithmetic coding has no useful floor";
}

TEST(ImageHeader, GarbageAndTruncation) {
  EXPECT_FALSE(read_image_header(span_of("not an image")));
  EXPECT_FALSE(read_image_header(span_of(std::string("\xFF\xD8\xFF\xE0\x00\x10JF", 8))));
  EXPECT_FALSE(read_image_header(span_of(std::string("\x89PNG\r\n\x1a\n", 8))));
}

// A decoder given a stream that claims more texels than its bytes can hold refuses it before allocating.
TEST(ImageHeader, ForgedJpegSizeIsRefusedBeforeDecoding) {
  const std::vector<std::uint8_t> rgb(64 * 64 * 3, 90);
  std::vector<std::uint8_t> jpeg = JpegEncoder().encode({rgb.data(), 64, 64, 64 * 3, 3}, 80);
  int w = 0, h = 0;
  EXPECT_EQ(decode_jpeg(jpeg, 3, w, h).size(), rgb.size());
  const std::size_t sof = std::size_t(std::search(jpeg.begin(), jpeg.end(), kSof0.begin(), kSof0.end()) - jpeg.begin());
  ASSERT_LT(sof, jpeg.size());
  jpeg[sof + 5] = jpeg[sof + 7] = 16000 >> 8;
  jpeg[sof + 6] = jpeg[sof + 8] = 16000 & 0xFF;
  try {
    decode_jpeg(jpeg, 3, w, h);
    ADD_FAILURE() << "decoded a " << jpeg.size() << "-byte JPEG claiming 16000x16000";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fewer than any JPEG that size holds"), std::string::npos) << e.what();
  }
}

// check() reads every entropy-coded bit as decode() does (at 1/8 scale): it tells the same streams
// apart, a whole one from one cut short or with its scan data damaged, and reports the full size.
TEST(JpegDecoder, CheckFailsWhereDecodeFails) {
  std::vector<std::uint8_t> rgb(136 * 72 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = std::uint8_t((i * 37) ^ (i >> 7));
  JpegDecoder decoder;
  for (int channels : {1, 3}) {
    const std::vector<std::uint8_t> jpeg = JpegEncoder().encode({rgb.data(), 136, 72, 136 * channels, channels}, 90);
    int w = 0, h = 0;
    decoder.check(jpeg, w, h);
    EXPECT_EQ(w, 136);
    EXPECT_EQ(h, 72);
    const std::vector<std::uint8_t> cut(jpeg.begin(), jpeg.begin() + std::ptrdiff_t(jpeg.size() * 3 / 4));
    EXPECT_THROW(decoder.decode(cut, 3, w, h), std::runtime_error);
    EXPECT_THROW(decoder.check(cut, w, h), std::runtime_error) << channels << " channels, cut to " << cut.size() << " bytes";
    // A run of 0xFF bytes mid-scan is no valid Huffman data.
    std::vector<std::uint8_t> damaged = jpeg;
    std::fill(damaged.end() - std::ptrdiff_t(jpeg.size() / 3), damaged.end() - 2, std::uint8_t(0xFF));
    EXPECT_THROW(decoder.decode(damaged, 3, w, h), std::runtime_error);
    EXPECT_THROW(decoder.check(damaged, w, h), std::runtime_error) << channels << " channels, damaged";
    EXPECT_THROW(decoder.check(jpeg, w, h, 136 * 71), std::runtime_error) << "more texels than the caller allows";
  }
}

double psnr_against(const std::vector<std::uint8_t>& decoded, const JpegImage& source) {
  double sum = 0;
  for (int y = 0; y < source.height; ++y)
    for (int x = 0; x < source.width * source.channels; ++x) {
      const double d = double(decoded[std::size_t(y * source.width * source.channels + x)]) - source.pixels[std::size_t(y) * std::size_t(source.pitch) + std::size_t(x)];
      sum += d * d;
    }
  return 10 * std::log10(255.0 * 255.0 * source.width * source.height * source.channels / std::max(sum, 1e-9));
}

// The ladder's encoder converts a tile to YCbCr once and codes it at every quality. Each stream is the
// one tjCompress2 writes from the pixels, byte for byte, whenever the chroma planes need no padding
// (grey, 4:4:4, or 4:2:0 with sides a multiple of 16), whatever the pitch (a tile inside a wider
// texture); a 4:2:0 tile with ragged sides (a texture's last column or row of tiles) has its chroma padded
// from the reduced plane instead of from the texels, which changes bits beyond the image and nothing a
// viewer sees: the same tables, a size within 1%, and a quality no more than 0.05 dB lower (in practice
// within 0.01 dB either way).
TEST(JpegEncoder, EncodingLoadedPlanesWritesTheStreamEncodeWrites) {
  const int texture_width = 211, texture_height = 150;
  std::vector<std::uint8_t> texture(std::size_t(texture_width) * texture_height * 3);
  for (std::size_t i = 0; i < texture.size(); ++i)
    texture[i] = std::uint8_t(((i / 3) % 211) + 40 * ((i * 2654435761u) >> 29) + 17 * (i % 3) + 30 * std::sin(double(i / 3 / 211) / 9.0));
  JpegEncoder once, planes;
  std::size_t identical = 0, ragged = 0;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{128, 128}, {16, 48}, {37, 23}, {1, 1}, {200, 9}, {211, 150}})
    for (int channels : {1, 3})
      for (Chroma chroma : {Chroma::Subsampled, Chroma::Full}) {
        const int pitch = channels == 3 ? texture_width * 3 : texture_width;
        const JpegImage image{texture.data() + (texture_height - h) / 2 * pitch, w, h, pitch, channels};
        const bool padded = channels == 3 && chroma == Chroma::Subsampled && (w % 16 || h % 16);
        planes.load_planes(image, chroma);
        for (int q : {5, 37, 80, 100}) {
          const std::vector<std::uint8_t> expected = once.encode(image, q, chroma);
          const std::span<const std::uint8_t> got = planes.encode_planes(q);
          const std::string what = std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(channels) + " channel(s), " +
                                   (chroma == Chroma::Full ? "4:4:4" : "4:2:0") + ", quality " + std::to_string(q);
          if (!padded) {
            EXPECT_TRUE(std::equal(got.begin(), got.end(), expected.begin(), expected.end())) << what << ": " << got.size() << " bytes against " << expected.size();
            ++identical;
            continue;
          }
          const std::vector<std::uint8_t> ours(got.begin(), got.end());
          EXPECT_EQ(split_jpeg_tables(ours).tables, split_jpeg_tables(expected).tables) << what;
          int dw = 0, dh = 0;
          const double a = psnr_against(decode_jpeg(ours, channels, dw, dh), image), b = psnr_against(decode_jpeg(expected, channels, dw, dh), image);
          EXPECT_GT(a, b - 0.05) << what << ": " << a << " dB against " << b;
          EXPECT_NEAR(double(ours.size()), double(expected.size()), 0.01 * double(expected.size())) << what;
          ++ragged;
        }
      }
  EXPECT_EQ(identical, 4u * (12 + 6 + 2));
  EXPECT_EQ(ragged, 4u * 4);
  EXPECT_THROW(JpegEncoder().encode_planes(80), std::logic_error);
}

}  // namespace
}  // namespace texmesh
