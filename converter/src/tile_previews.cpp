#include "tile_previews.h"

#include <algorithm>
#include <cmath>


namespace texmesh {
namespace {

// A perceptually ordered blue - cyan - yellow - red scale.
void heat(double t, double rgb[3]) {
  t = std::clamp(t, 0.0, 1.0);
  static const double stops[4][3] = {{0.15, 0.25, 0.85}, {0.1, 0.8, 0.85}, {0.95, 0.9, 0.2}, {0.9, 0.15, 0.1}};
  const double x = t * 3;
  const int i = std::min(2, static_cast<int>(x));
  const double f = x - i;
  for (int k = 0; k < 3; ++k) rgb[k] = stops[i][k] * (1 - f) + stops[i + 1][k] * f;
}

}  // namespace

void write_tile_preview(const std::filesystem::path& path, const Pixels& texture, const TileGrid& grid, const std::vector<double>& values,
                        const std::vector<std::uint8_t>& used) {
  const Pixels& small = texture;
  Pixels out;
  out.width = small.width;
  out.height = small.height;
  out.channels = 3;
  out.data.resize(std::size_t(out.width) * std::size_t(out.height) * 3);
  const double sx = double(grid.width) / out.width, sy = double(grid.height) / out.height;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const int tx = std::min(grid.columns - 1, static_cast<int>(x * sx) / grid.tileWidth);
      const int ty = std::min(grid.rows - 1, static_cast<int>(y * sy) / grid.tileHeight);
      const std::size_t t = std::size_t(ty * grid.columns + tx);
      const std::uint8_t* src = &small.data[(std::size_t(y) * std::size_t(small.width) + std::size_t(x)) * std::size_t(small.channels)];
      const double grey = small.channels >= 3 ? (0.3 * src[0] + 0.59 * src[1] + 0.11 * src[2]) / 255.0 : src[0] / 255.0;
      double c[3] = {0.5, 0.5, 0.5};
      if (used[t]) heat(values[t], c);
      // the tile's colour over the texture's luminance (plain grey for unused tiles), a thin line on borders
      const bool border = static_cast<int>(x * sx) % grid.tileWidth < sx || static_cast<int>(y * sy) % grid.tileHeight < sy;
      for (int k = 0; k < 3; ++k) {
        const double v = border ? 0.0 : (used[t] ? 0.45 * grey + 0.55 * c[k] * (0.35 + 0.65 * grey) : 0.35 + 0.3 * grey);
        out.data[(std::size_t(y) * std::size_t(out.width) + std::size_t(x)) * 3 + std::size_t(k)] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255);
      }
    }
  std::filesystem::create_directories(path.parent_path());
  write_png(path, out);
}

}  // namespace texmesh
