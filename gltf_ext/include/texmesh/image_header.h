// Width and height from the first bytes of a PNG or JPEG, without decoding it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace texmesh {

struct ImageHeader {
  std::string mimeType;  // image/png or image/jpeg
  int width = 0;
  int height = 0;
  int channels = 0;
};

// nullopt when the bytes are neither a PNG nor a JPEG with a frame header.
std::optional<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes);

}  // namespace texmesh
