#include "texture_canvas.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "texmesh/jpeg_codec.h"

namespace texmesh {
namespace {

std::vector<std::uint8_t> solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  std::vector<std::uint8_t> px(std::size_t(w) * std::size_t(h) * 3);
  for (std::size_t i = 0; i < px.size(); i += 3) px[i] = r, px[i + 1] = g, px[i + 2] = b;
  return px;
}

TEST(TextureCanvas, StartsAsTheFallbackScaledUp) {
  const std::vector<std::uint8_t> px = solid(32, 32, 200, 40, 40);
  JpegEncoder encoder;
  const std::vector<std::uint8_t> fallback = encoder.encode({px.data(), 32, 32, 32 * 3, 3}, 95);
  const TextureCanvas canvas(128, 96, fallback);
  ASSERT_EQ(canvas.pixels().size(), 128u * 96 * 3);
  for (std::size_t i = 0; i < canvas.pixels().size(); i += 3) {
    ASSERT_NEAR(canvas.pixels()[i], 200, 4);
    ASSERT_NEAR(canvas.pixels()[i + 1], 40, 4);
  }
}

TEST(TextureCanvas, ABrokenFallbackLeavesGrey) {
  const std::vector<std::uint8_t> junk{0xFF, 0xD8, 1, 2, 3};
  const TextureCanvas canvas(16, 16, junk);
  for (std::uint8_t v : canvas.pixels()) ASSERT_EQ(v, 128);
}

TEST(TextureCanvas, PastesTilesAtTheirRectangleOnly) {
  TextureCanvas canvas(64, 64, {});
  canvas.paste(16, 32, 16, 16, solid(16, 16, 10, 250, 10));
  auto at = [&](int x, int y, int k) { return canvas.pixels()[(std::size_t(y) * 64 + std::size_t(x)) * 3 + std::size_t(k)]; };
  EXPECT_EQ(at(16, 32, 1), 250);
  EXPECT_EQ(at(31, 47, 1), 250);
  EXPECT_EQ(at(15, 32, 1), 128);
  EXPECT_EQ(at(32, 47, 1), 128);
  EXPECT_EQ(at(16, 48, 1), 128);
  // The encoded result decodes to the same picture within JPEG's error.
  int w = 0, h = 0;
  const std::vector<std::uint8_t> back = decode_jpeg(canvas.encode_jpeg(95), 3, w, h);
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 64);
  EXPECT_NEAR(back[(std::size_t(40) * 64 + 24) * 3 + 1], 250, 6);
}

TEST(TextureCanvas, RefusesATileOutsideTheTexture) {
  TextureCanvas canvas(32, 32, {});
  EXPECT_THROW(canvas.paste(24, 0, 16, 16, solid(16, 16, 0, 0, 0)), std::exception);
  EXPECT_THROW(canvas.paste(0, 0, 16, 16, solid(8, 8, 0, 0, 0)), std::exception);
}

}  // namespace
}  // namespace texmesh
