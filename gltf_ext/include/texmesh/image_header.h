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
  int bitsPerChannel = 0;  // PNG bit depth (1-16, palette indices for a palette); JPEG sample precision (8, 12, 16)
  // The fewest bytes any valid file with these dimensions can hold (0 when the coding has no useful floor:
  // arithmetic-coded JPEG). A file smaller than this is cut short or lies about its size, which a reader
  // can tell before allocating width x height pixels. PNG: deflate packs at most 1032 bytes of rows into
  // one. Huffman JPEG: every 8x8 block of the full-resolution components costs at least one bit (its DC
  // code), and at least half the image's blocks belong to such components.
  std::uint64_t minimumFileBytes = 0;
};

// nullopt when the bytes are neither a PNG nor a JPEG with a frame header.
std::optional<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes);

}  // namespace texmesh
