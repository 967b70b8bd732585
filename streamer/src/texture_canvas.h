// The client's full-resolution texture: starts as the core's fallback JPEG scaled up (what a dropped
// tile keeps), and receives every decoded tile at its rectangle.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace texmesh {

class TextureCanvas {
 public:
  // An empty or undecodable fallback leaves mid grey.
  TextureCanvas(int width, int height, std::span<const std::uint8_t> fallback_jpeg);
  void paste(int x0, int y0, int w, int h, const std::vector<std::uint8_t>& rgb);
  std::vector<std::uint8_t> encode_jpeg(int quality) const;
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& pixels() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace texmesh
