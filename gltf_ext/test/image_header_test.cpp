#include "texmesh/image_header.h"

#include <gtest/gtest.h>

#include <algorithm>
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

}  // namespace
}  // namespace texmesh
