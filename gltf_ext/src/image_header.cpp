#include "texmesh/image_header.h"

#include <algorithm>

namespace texmesh {
namespace {

std::uint32_t be32(std::span<const std::uint8_t> b, std::size_t at) {
  return (std::uint32_t(b[at]) << 24) | (std::uint32_t(b[at + 1]) << 16) | (std::uint32_t(b[at + 2]) << 8) | b[at + 3];
}
std::uint32_t be16(std::span<const std::uint8_t> b, std::size_t at) { return (std::uint32_t(b[at]) << 8) | b[at + 1]; }

std::optional<ImageHeader> png(std::span<const std::uint8_t> b) {
  static const std::uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (b.size() < 29) return std::nullopt;
  for (int i = 0; i < 8; ++i)
    if (b[std::size_t(i)] != sig[i]) return std::nullopt;
  if (b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
  static const int channels_of_color_type[7] = {1, 0, 3, 1, 2, 0, 4};
  const std::uint8_t color_type = b[25];
  ImageHeader h{"image/png", int(be32(b, 16)), int(be32(b, 20)), color_type < 7 ? channels_of_color_type[color_type] : 0};
  h.bitsPerChannel = b[24];
  const std::uint64_t bits_per_row = std::uint64_t(be32(b, 16)) * std::uint64_t(std::max(h.channels, 1)) * b[24];
  constexpr std::uint64_t kDeflateMaxRatio = 1032;
  h.minimumFileBytes = (bits_per_row + 7) / 8 * be32(b, 20) / kDeflateMaxRatio;
  return h;
}

std::optional<ImageHeader> jpeg(std::span<const std::uint8_t> b) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return std::nullopt;
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return std::nullopt;
    const std::uint8_t marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
      at += 2;
      continue;
    }
    const std::size_t length = be16(b, at + 2);
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (at + 10 > b.size()) return std::nullopt;
      ImageHeader h{"image/jpeg", int(be16(b, at + 7)), int(be16(b, at + 5)), int(b[at + 9])};
      h.bitsPerChannel = b[at + 4];
      const bool arithmetic = marker >= 0xC9;
      const std::uint64_t blocks = (std::uint64_t(h.width) + 7) / 8 * ((std::uint64_t(h.height) + 7) / 8);
      h.minimumFileBytes = arithmetic ? 0 : blocks / 2 / 8;
      return h;
    }
    if (marker == 0xDA || length < 2) return std::nullopt;  // scan data before any frame header
    at += 2 + length;
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageHeader> read_image_header(std::span<const std::uint8_t> bytes) {
  if (auto h = png(bytes)) return h;
  return jpeg(bytes);
}

}  // namespace texmesh
