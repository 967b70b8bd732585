// The core texture's reduction (issue 14, item 3): at any factor, as the client shows it (scaled back up
// bilinearly), within 0.5 dB of OpenImageIO's Lanczos-3, the filter convert used before and the one
// people compare with. The box filter it replaced at fractional factors lost 3.8 dB at 1024 -> 1000.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <cmath>

#include "../../converter/test/test_files.h"
#include "texmesh/image_io.h"
#include "texmesh/image_scale.h"

namespace texmesh {
namespace {

Pixels lanczos(const Pixels& in, int width, int height) {
  Pixels out{width, height, in.channels, std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height) * std::size_t(in.channels))};
  const OIIO::ImageBuf src(OIIO::ImageSpec(in.width, in.height, in.channels, OIIO::TypeDesc::UINT8), const_cast<std::uint8_t*>(in.data.data()));
  OIIO::ImageBuf dst(OIIO::ImageSpec(width, height, in.channels, OIIO::TypeDesc::UINT8), out.data.data());
  EXPECT_TRUE(OIIO::ImageBufAlgo::resize(dst, src));
  return out;
}

double shown_psnr(const Pixels& reduced, const Pixels& source) {
  const std::vector<std::uint8_t> shown =
      scale_bilinear(reduced.data, reduced.width, reduced.height, reduced.channels, source.width, source.height);
  double se = 0;
  for (std::size_t i = 0; i < shown.size(); ++i) se += (double(shown[i]) - source.data[i]) * (double(shown[i]) - source.data[i]);
  return 10 * std::log10(255.0 * 255.0 / std::max(se / double(shown.size()), 1e-12));
}

void expect_near_lanczos(const Pixels& source, int side, const std::string& what) {
  const Pixels ours = resize_to_fit(source, side);
  ASSERT_EQ(std::max(ours.width, ours.height), side) << what;
  const double mine = shown_psnr(ours, source), theirs = shown_psnr(lanczos(source, ours.width, ours.height), source);
  EXPECT_GT(mine, theirs - 0.5) << what << " reduced to " << side << ": " << mine << " dB against Lanczos-3's " << theirs;
}

// Detail at every scale: smooth colour fields, sharp edges and texel noise, as a scan's texture has.
Pixels generated(int width, int height, int channels) {
  Pixels px{width, height, channels, std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height) * std::size_t(channels))};
  std::uint32_t noise = 12345;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int k = 0; k < channels; ++k) {
        noise = noise * 1664525u + 1013904223u;
        const double smooth = 90 * std::sin(x * 0.021 + k) * std::cos(y * 0.017 - k), edge = ((x / 37 + y / 23) % 2) ? 40 : -40;
        const double v = 128 + smooth + edge + double(noise >> 27) - 16;
        px.data[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) + std::size_t(k)] = std::uint8_t(std::clamp(v, 0.0, 255.0));
      }
  return px;
}

TEST(Reduction, EveryFactorStaysWithinHalfADecibelOfLanczos) {
  const Pixels rgb = generated(1100, 700, 3);
  for (int side : {1070, 1024, 800, 537, 270, 100}) expect_near_lanczos(rgb, side, "generated 1100x700 RGB");
  expect_near_lanczos(generated(611, 613, 1), 300, "generated 611x613 grey");
  expect_near_lanczos(generated(640, 480, 4), 250, "generated 640x480 RGBA");
}

TEST(Reduction, ScanTexturesStayWithinHalfADecibelOfLanczos) {
  TEXMESH_REQUIRE_SHARED_DATA();
  const std::filesystem::path meshes = test::shared_data() / "meshes";
  const struct {
    const char* file;
    int side;
  } cases[] = {{"smithsonian_usnm_1145291/usnm_1145291_diffuse.jpg", 1000},
               {"smithsonian_usnm_1145291/usnm_1145291_diffuse.jpg", 1500},
               {"spot/spot_texture.png", 1000},
               {"ycb_banana/texture_map.png", 1000}};
  for (const auto& c : cases) expect_near_lanczos(load_pixels(probe_image(meshes / c.file, c.file, 0)), c.side, c.file);
}

TEST(Reduction, AFlatImageStaysFlatWhateverItsSize) {
  // The weights of every output texel sum to one, at the edges too and where the source has fewer texels
  // than the kernel has taps.
  for (const auto& [w, h, side] : {std::tuple{3, 2, 2}, {5, 1, 4}, {1, 7, 3}, {2, 9, 5}, {1000, 3, 999}, {17, 4099, 1000}}) {
    const Pixels flat{w, h, 2, std::vector<std::uint8_t>(std::size_t(w) * std::size_t(h) * 2, 200)};
    const Pixels out = resize_to_fit(flat, side);
    ASSERT_EQ(std::max(out.width, out.height), side);
    for (std::uint8_t v : out.data) ASSERT_EQ(v, 200) << w << "x" << h << " to " << side;
  }
}

}  // namespace
}  // namespace texmesh
