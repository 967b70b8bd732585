// JPEG through TurboJPEG, and the split of a baseline JPEG into the tables every tile of one quality
// shares (APP0, DQT, DHT: a "tables-only" stream, SOI ... EOI) and the tile's own abbreviated stream
// (SOI, SOF, SOS, entropy-coded data, EOI). Splicing the tables (without their EOI) in front of a tile
// (without its SOI) gives back a standard JPEG any decoder reads.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace texmesh {

struct JpegImage {
  const std::uint8_t* pixels = nullptr;  // top-left texel of the rectangle to encode
  int width = 0, height = 0;
  int pitch = 0;     // bytes per row of the source
  int channels = 3;  // 1 (grey) or 3 (RGB)
};

// 4:2:0 halves the chroma resolution, as photographs afford; full keeps it, for data a colour model does
// not fit (a normal map's or a metallic-roughness map's independent channels).
enum class Chroma { Subsampled, Full };

class JpegEncoder {
 public:
  JpegEncoder();
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;
  // Baseline JPEG (grey stays grey), standard Huffman tables.
  std::vector<std::uint8_t> encode(const JpegImage& image, int quality, Chroma chroma = Chroma::Subsampled);

  // For one image at many qualities: load_planes converts it once to the JPEG's colour planes (YCbCr,
  // chroma subsampled as asked), and each encode_planes only transforms, quantises and codes them,
  // a quarter less work than encode. The stream stays valid until the encoder's next call. It is
  // byte-identical to encode()'s unless 4:2:0 chroma needs padding (sides not multiples of 16), where
  // the padding beyond the image comes from the reduced plane: same tables and quality, other bits.
  void load_planes(const JpegImage& image, Chroma chroma = Chroma::Subsampled);
  std::span<const std::uint8_t> encode_planes(int quality);

 private:
  void reserve_output(int width, int height, int subsampling);

  void* handle_;
  unsigned char* buffer_ = nullptr;  // reused across calls: one allocation per encoder, not per tile
  unsigned long capacity_ = 0;
  std::vector<std::uint8_t> planes_;  // the loaded image's Y, Cb, Cr planes, one after the other
  int planes_width_ = 0, planes_height_ = 0, planes_subsampling_ = -1;
};

struct JpegParts {
  std::vector<std::uint8_t> tables;  // SOI, APP0, DQT, DHT, EOI
  std::vector<std::uint8_t> tile;    // SOI, SOF, SOS, data, EOI
};

// Throws std::runtime_error when `jpeg` is not a baseline stream with its tables before the scan.
JpegParts split_jpeg_tables(std::span<const std::uint8_t> jpeg);
// The inverse of split_jpeg_tables: one decodable stream of a quality's shared tables and a tile stored
// without them (the spec's tile files). Checks only the lengths (throws std::runtime_error for a part
// shorter than its markers); a mismatched pair fails in decode_jpeg.
std::vector<std::uint8_t> splice_jpeg_tables(std::span<const std::uint8_t> tables, std::span<const std::uint8_t> tile);

// Which stream a decoder read, to tell later that bytes read back are the same ones (ValidationOptions'
// decodedBefore): a 64-bit hash of the bytes mixed with their length. Not a defence against forgery.
std::uint64_t stream_fingerprint(std::span<const std::uint8_t> bytes);

// Decodes to 8-bit pixels (`channels` 1 or 3). Throws std::runtime_error on a corrupt stream, and before
// allocating anything when the header claims more than `max_pixels` texels.
std::vector<std::uint8_t> decode_jpeg(std::span<const std::uint8_t> jpeg, int channels, int& width, int& height,
                                      std::uint64_t max_pixels = std::uint64_t(1) << 28);

// The same with one TurboJPEG handle and one pixel buffer kept across calls, for loops over many tiles.
class JpegDecoder {
 public:
  JpegDecoder();
  ~JpegDecoder();
  JpegDecoder(const JpegDecoder&) = delete;
  JpegDecoder& operator=(const JpegDecoder&) = delete;
  // The pixels stay valid until the next call.
  const std::vector<std::uint8_t>& decode(std::span<const std::uint8_t> jpeg, int channels, int& width, int& height,
                                          std::uint64_t max_pixels = std::uint64_t(1) << 28);
  // Whether the stream decodes, as decode would tell (same errors), and its size: every entropy-coded
  // bit is read, but each 8x8 block is reconstructed only as its mean (TurboJPEG's 1/8 scale), which
  // costs a fraction of the full inverse DCT and colour conversion. For checks that keep no pixels.
  void check(std::span<const std::uint8_t> jpeg, int& width, int& height, std::uint64_t max_pixels = std::uint64_t(1) << 28);
  // Only the header's size, checked as decode checks it (throws the same errors for a bad header).
  void read_size(std::span<const std::uint8_t> jpeg, int& width, int& height, std::uint64_t max_pixels = std::uint64_t(1) << 28);
  // The last decode's pixels, handed over (the next decode allocates afresh).
  std::vector<std::uint8_t> take_pixels() { return std::move(pixels_); }

 private:
  void* handle_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace texmesh
