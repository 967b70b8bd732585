// How a client scales the core's fallback image up to the full texture: bilinear, texel centres aligned.
// The converter measures the fallback's distortion through the same function the client shows it with.
#pragma once

#include <cstdint>
#include <vector>

namespace texmesh {

// `small`: sw x sh x channels, tightly packed; returns width x height x channels.
std::vector<std::uint8_t> scale_bilinear(const std::vector<std::uint8_t>& small, int sw, int sh, int channels, int width, int height);

// The same texels, only the w x h rectangle at (x0, y0) of the width x height output (inside it).
std::vector<std::uint8_t> scale_bilinear_rect(const std::vector<std::uint8_t>& small, int sw, int sh, int channels, int width, int height, int x0,
                                              int y0, int w, int h);

}  // namespace texmesh
