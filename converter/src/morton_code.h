// Morton (Z-order) codes: 21 bits an axis, interleaved, over a cube around a set of points. Points
// near each other get codes near each other, and the points whose codes share their first k bits fill
// one cell of a regular subdivision of the cube: splitting them at the next bit halves that cell.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace texmesh {

class MortonGrid {
 public:
  // The cube whose side is the largest extent of the points' bounds (x, y, z triples in `coords`), so
  // that every cell is a cube: a flat surface is not cut across its thickness as often as along it.
  template <typename T>
  explicit MortonGrid(const std::vector<T>& coords) {
    double hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int d = 0; d < 3; ++d) lo_[d] = INFINITY;
    for (std::size_t i = 0; i + 2 < coords.size(); i += 3)
      for (int d = 0; d < 3; ++d) lo_[d] = std::min(lo_[d], double(coords[i + std::size_t(d)])), hi[d] = std::max(hi[d], double(coords[i + std::size_t(d)]));
    const double side = std::max({hi[0] - lo_[0], hi[1] - lo_[1], hi[2] - lo_[2]});
    cells_ = side > 0 ? double(kLastCell) / side : 0.0;
  }

  std::uint64_t code(double x, double y, double z) const {
    const double p[3] = {x, y, z};
    std::uint64_t code = 0;
    for (int d = 0; d < 3; ++d) {
      const double cell = (p[d] - lo_[d]) * cells_;
      // A NaN coordinate goes to the first cell, not to an undefined conversion.
      code |= spread3(cell >= 0 ? std::uint64_t(std::min(cell, double(kLastCell))) : 0) << d;
    }
    return code;
  }

  static constexpr int kBits = 63;

 private:
  static constexpr std::uint64_t kLastCell = 0x1FFFFF;

  // Spreads the low 21 bits of x to every third bit.
  static std::uint64_t spread3(std::uint64_t x) {
    x &= kLastCell;
    x = (x | x << 32) & 0x1F00000000FFFFull;
    x = (x | x << 16) & 0x1F0000FF0000FFull;
    x = (x | x << 8) & 0x100F00F00F00F00Full;
    x = (x | x << 4) & 0x10C30C30C30C30C3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
  }

  double lo_[3];
  double cells_;  // cells per unit of length
};

}  // namespace texmesh
