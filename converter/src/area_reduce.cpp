// resize_to_fit (texmesh/image_io.h): an exact box filter. Each output texel is the mean of the source
// area it covers, fractional texels at its edges weighted by their share. A reduction by an integer
// factor is a plain k x k mean. Separable, so the cost is about two passes over the source whatever the
// factor (OpenImageIO's Lanczos took 12-48 taps per axis; issue 14), and no buffer beyond two rows.
#include <algorithm>
#include <cmath>
#include <functional>

#include "texmesh/image_io.h"

namespace texmesh {
namespace {

// The source texels output texel j covers along one axis, and how much of each.
struct Footprint {
  int first = 0;
  std::vector<float> weights;  // sum to 1
};

std::vector<Footprint> footprints(int source, int target) {
  const double ratio = double(source) / double(target);
  std::vector<Footprint> out(static_cast<std::size_t>(target));
  for (int j = 0; j < target; ++j) {
    const double lo = j * ratio, hi = std::min(double(source), (j + 1) * ratio);
    Footprint& f = out[std::size_t(j)];
    f.first = int(std::floor(lo));
    for (int i = f.first; i < source && i < hi; ++i) f.weights.push_back(float((std::min(hi, double(i + 1)) - std::max(lo, double(i))) / (hi - lo)));
  }
  return out;
}

// Reduction by whole factors kx, ky: every output texel the rounded mean of a kx x ky block, summed in
// integers (the common case: power-of-two textures to a power-of-two fallback).
// Columns first: the ky source rows of an output row are added into one row of sums (contiguous, so it
// vectorises), then each kx-wide group of it is added across. Channels and (for 2 and 4; 0 = any) the
// factor across are fixed, so the compiler unrolls that.
template <std::size_t c, std::size_t fixed_kx>
void reduce_blocks(const Pixels& in, Pixels& out, const std::function<void(int, int)>& progress) {
  const std::size_t kx = fixed_kx ? fixed_kx : std::size_t(in.width / out.width), ky = std::size_t(in.height / out.height);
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

// Any other factor: each output row the weighted sum of its source rows, each reduced across first.
void reduce_areas(const Pixels& in, Pixels& out, const std::function<void(int, int)>& progress) {
  const std::size_t c = std::size_t(in.channels), row = std::size_t(out.width) * c;
  const std::vector<Footprint> across = footprints(in.width, out.width), down = footprints(in.height, out.height);
  std::vector<float> narrow(row), sum(row);
  int narrowed = -1;  // the source row `narrow` holds: a row on a boundary serves two output rows
  auto narrow_row = [&](int y) {
    if (y == narrowed) return;
    const std::uint8_t* src = &in.data[std::size_t(y) * std::size_t(in.width) * c];
    for (std::size_t x = 0; x < std::size_t(out.width); ++x) {
      const Footprint& f = across[x];
      for (std::size_t k = 0; k < c; ++k) {
        float v = 0;
        for (std::size_t t = 0; t < f.weights.size(); ++t) v += f.weights[t] * float(src[(std::size_t(f.first) + t) * c + k]);
        narrow[x * c + k] = v;
      }
    }
    narrowed = y;
  };
  for (int y = 0; y < out.height; ++y) {
    const Footprint& f = down[std::size_t(y)];
    std::fill(sum.begin(), sum.end(), 0.0f);
    for (std::size_t t = 0; t < f.weights.size(); ++t) {
      narrow_row(f.first + int(t));
      for (std::size_t i = 0; i < row; ++i) sum[i] += f.weights[t] * narrow[i];
    }
    std::uint8_t* o = &out.data[std::size_t(y) * row];
    for (std::size_t i = 0; i < row; ++i) o[i] = std::uint8_t(std::clamp(std::lround(sum[i]), 0L, 255L));
    if (progress && ((y + 1) % 64 == 0 || y + 1 == out.height)) progress(y + 1, out.height);
  }
}

}  // namespace

// Progress comes every 64 output rows, so a large reduction reports (and a Ctrl-C lands) between them.
Pixels resize_to_fit(const Pixels& pixels, int max_side, const std::function<void(int rows_done, int rows)>& progress) {
  const int longer = std::max(pixels.width, pixels.height);
  if (longer <= max_side) return pixels;
  const double scale = double(max_side) / longer;
  Pixels out;
  out.width = std::max(1, static_cast<int>(pixels.width * scale + 0.5));
  out.height = std::max(1, static_cast<int>(pixels.height * scale + 0.5));
  out.channels = pixels.channels;
  out.data.resize(std::size_t(out.width) * std::size_t(out.height) * std::size_t(out.channels));
  if (pixels.width % out.width != 0 || pixels.height % out.height != 0) {
    reduce_areas(pixels, out, progress);
    return out;
  }
  const int kx = pixels.width / out.width;
  auto blocks = [&]<std::size_t c>() {
    if (kx == 2) reduce_blocks<c, 2>(pixels, out, progress);
    else if (kx == 4) reduce_blocks<c, 4>(pixels, out, progress);
    else reduce_blocks<c, 0>(pixels, out, progress);
  };
  if (pixels.channels == 1) blocks.operator()<1>();
  else if (pixels.channels == 2) blocks.operator()<2>();
  else if (pixels.channels == 3) blocks.operator()<3>();
  else blocks.operator()<4>();
  return out;
}

}  // namespace texmesh
