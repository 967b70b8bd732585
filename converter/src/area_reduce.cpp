// resize_to_fit (texmesh/image_io.h). A reduction by whole factors is a plain k x k mean: about the cost
// of one pass over the source, within 0.4 dB of Lanczos-3 as the client shows it. Any other factor goes
// to the widened cubic (cubic_reduce.cpp): a box whose footprint straddles texels blurs, by up to 3.8 dB
// at factors near 1 (issue 14, item 3).
#include <algorithm>
#include <cstdint>
#include <functional>

#include "cubic_reduce.h"
#include "texmesh/image_io.h"

namespace texmesh {
namespace {

// Reduction by whole factors kx, ky: every output texel the rounded mean of a kx x ky block, summed in
// integers (the common case: power-of-two textures to a power-of-two fallback).
// Columns first: the ky source rows of an output row are added into one row of sums (contiguous, so it
// vectorises), then each kx-wide group of it is added across. Channels and (for square factors of 2 and 4;
// 0 = any) the factor are fixed, so the compiler unrolls that and divides by a multiplication (a division
// per texel had cost half the time).
template <std::size_t c, std::size_t fixed_k>
void reduce_blocks(const Pixels& in, Pixels& out, const std::function<void(int, int)>& progress) {
  const std::size_t kx = fixed_k ? fixed_k : std::size_t(in.width / out.width), ky = fixed_k ? fixed_k : std::size_t(in.height / out.height);
  const std::size_t in_row = std::size_t(in.width) * c, row = std::size_t(out.width) * c, n = kx * ky;
  std::vector<std::uint32_t> columns(in_row);
  for (int y = 0; y < out.height; ++y) {
    std::fill(columns.begin(), columns.end(), 0u);
    for (std::size_t r = 0; r < ky; ++r) {
      const std::uint8_t* src = &in.data[(std::size_t(y) * ky + r) * in_row];
      for (std::size_t i = 0; i < in_row; ++i) columns[i] += src[i];
    }
    std::uint8_t* o = &out.data[std::size_t(y) * row];
    for (std::size_t x = 0; x < std::size_t(out.width); ++x)
      for (std::size_t k = 0; k < c; ++k) {
        std::uint32_t sum = 0;
        for (std::size_t t = 0; t < kx; ++t) sum += columns[(x * kx + t) * c + k];
        o[x * c + k] = std::uint8_t((sum + n / 2) / n);
      }
    if (progress && ((y + 1) % 64 == 0 || y + 1 == out.height)) progress(y + 1, out.height);
  }
}

// `out` a whole factor smaller than `in` on each side.
void reduce_by_blocks(const Pixels& in, Pixels& out, const std::function<void(int, int)>& progress) {
  const int kx = in.width / out.width, ky = in.height / out.height;
  auto blocks = [&]<std::size_t c>() {
    if (kx == 2 && ky == 2) reduce_blocks<c, 2>(in, out, progress);
    else if (kx == 4 && ky == 4) reduce_blocks<c, 4>(in, out, progress);
    else reduce_blocks<c, 0>(in, out, progress);
  };
  if (in.channels == 1) blocks.operator()<1>();
  else if (in.channels == 2) blocks.operator()<2>();
  else if (in.channels == 3) blocks.operator()<3>();
  else blocks.operator()<4>();
}

Pixels sized(int width, int height, int channels) {
  return Pixels{width, height, channels, std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height) * std::size_t(channels))};
}

}  // namespace

// Progress comes every 64 output rows (16 for a fractional factor), so a large reduction reports (and a
// Ctrl-C lands) between them.
Pixels resize_to_fit(const Pixels& pixels, int max_side, const std::function<void(int rows_done, int rows)>& progress) {
  const int longer = std::max(pixels.width, pixels.height);
  if (longer <= max_side) return pixels;
  const double scale = double(max_side) / longer;
  Pixels out = sized(std::max(1, static_cast<int>(pixels.width * scale + 0.5)), std::max(1, static_cast<int>(pixels.height * scale + 0.5)),
                     pixels.channels);
  if (pixels.width % out.width == 0 && pixels.height % out.height == 0) {
    reduce_by_blocks(pixels, out, progress);
    return out;
  }
  // A factor of 4 or more is first halved by 2x2 means until the cubic has between 2 and 4 left (as
  // Pillow's reducing_gap): the cubic's cost grows with the source, the means' hardly, and on the shared
  // textures this costs 0.1 dB (4096 to 1000: 33.67 dB against 33.74, Lanczos-3 33.78) at a third of the time.
  Pixels halved;
  const Pixels* source = &pixels;
  while (source->width % 2 == 0 && source->height % 2 == 0 && source->width >= 4 * out.width && source->height >= 4 * out.height) {
    Pixels half = sized(source->width / 2, source->height / 2, pixels.channels);
    reduce_by_blocks(*source, half, {});
    halved = std::move(half);
    source = &halved;
  }
  reduce_cubic(*source, out, progress);
  return out;
}

}  // namespace texmesh
