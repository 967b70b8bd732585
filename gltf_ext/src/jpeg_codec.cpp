#include "texmesh/jpeg_codec.h"

#include <turbojpeg.h>

#include <stdexcept>
#include <string>
#include <string_view>

#include "texmesh/image_header.h"

namespace texmesh {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {
  if (!handle_) throw std::runtime_error("TurboJPEG: cannot create an encoder");
}

JpegEncoder::~JpegEncoder() {
  tjFree(buffer_);
  tjDestroy(static_cast<tjhandle>(handle_));
}

namespace {

int subsampling_of(const JpegImage& image, Chroma chroma) {
  return image.channels == 1 ? TJSAMP_GRAY : (chroma == Chroma::Full ? TJSAMP_444 : TJSAMP_420);
}

}  // namespace

void JpegEncoder::reserve_output(int width, int height, int subsampling) {
  const unsigned long bound = tjBufSize(width, height, subsampling);
  if (bound <= capacity_) return;
  tjFree(buffer_);
  buffer_ = tjAlloc(static_cast<int>(bound));
  capacity_ = buffer_ ? bound : 0;
  if (!buffer_) throw std::runtime_error("TurboJPEG: out of memory");
}

std::vector<std::uint8_t> JpegEncoder::encode(const JpegImage& image, int quality, Chroma chroma) {
  const int format = image.channels == 1 ? TJPF_GRAY : TJPF_RGB;
  const int subsampling = subsampling_of(image, chroma);
  reserve_output(image.width, image.height, subsampling);
  unsigned long size = capacity_;
  if (tjCompress2(static_cast<tjhandle>(handle_), image.pixels, image.width, image.pitch, image.height, format, &buffer_, &size, subsampling,
                  quality, TJFLAG_ACCURATEDCT | TJFLAG_NOREALLOC) != 0)
    throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(static_cast<tjhandle>(handle_)));
  return {buffer_, buffer_ + size};
}

void JpegEncoder::load_planes(const JpegImage& image, Chroma chroma) {
  const int format = image.channels == 1 ? TJPF_GRAY : TJPF_RGB;
  const int subsampling = subsampling_of(image, chroma);
  const unsigned long bytes = tjBufSizeYUV2(image.width, 1, image.height, subsampling);
  if (bytes == static_cast<unsigned long>(-1)) throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(static_cast<tjhandle>(handle_)));
  planes_.resize(bytes);
  planes_subsampling_ = -1;  // nothing loaded until the conversion succeeds
  // The same colour conversion and chroma downsampling tjCompress2 runs inside (libjpeg's own code).
  if (tjEncodeYUV3(static_cast<tjhandle>(handle_), image.pixels, image.width, image.pitch, image.height, format, planes_.data(), 1, subsampling,
                   TJFLAG_ACCURATEDCT) != 0)
    throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(static_cast<tjhandle>(handle_)));
  planes_width_ = image.width;
  planes_height_ = image.height;
  planes_subsampling_ = subsampling;
}

std::span<const std::uint8_t> JpegEncoder::encode_planes(int quality) {
  if (planes_subsampling_ < 0) throw std::logic_error("JpegEncoder::encode_planes before load_planes");
  reserve_output(planes_width_, planes_height_, planes_subsampling_);
  unsigned long size = capacity_;
  if (tjCompressFromYUV(static_cast<tjhandle>(handle_), planes_.data(), planes_width_, 1, planes_height_, planes_subsampling_, &buffer_, &size, quality,
                        TJFLAG_ACCURATEDCT | TJFLAG_NOREALLOC) != 0)
    throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(static_cast<tjhandle>(handle_)));
  return {buffer_, size};
}

JpegParts split_jpeg_tables(std::span<const std::uint8_t> j) {
  if (j.size() < 4 || j[0] != 0xFF || j[1] != 0xD8) throw std::runtime_error("not a JPEG stream");
  JpegParts parts;
  parts.tables = {0xFF, 0xD8};
  parts.tile = {0xFF, 0xD8};
  std::size_t at = 2;
  while (true) {
    if (at + 4 > j.size() || j[at] != 0xFF) throw std::runtime_error("JPEG stream ends before its scan");
    const std::uint8_t marker = j[at + 1];
    if (marker == 0xDA) break;  // start of scan: the rest belongs to the tile
    const std::size_t length = (std::size_t(j[at + 2]) << 8) | j[at + 3];
    if (length < 2 || at + 2 + length > j.size()) throw std::runtime_error("JPEG segment runs past the end");
    const bool shared = marker == 0xE0 || marker == 0xDB || marker == 0xC4;  // APP0 JFIF, DQT, DHT
    auto& to = shared ? parts.tables : parts.tile;
    to.insert(to.end(), j.begin() + std::ptrdiff_t(at), j.begin() + std::ptrdiff_t(at + 2 + length));
    at += 2 + length;
  }
  parts.tile.insert(parts.tile.end(), j.begin() + std::ptrdiff_t(at), j.end());
  parts.tables.insert(parts.tables.end(), {0xFF, 0xD9});
  return parts;
}

std::vector<std::uint8_t> splice_jpeg_tables(std::span<const std::uint8_t> tables, std::span<const std::uint8_t> tile) {
  if (tables.size() < 4 || tile.size() < 4) throw std::runtime_error("JPEG part too short to splice");
  std::vector<std::uint8_t> out(tables.begin(), tables.end() - 2);  // without EOI
  out.insert(out.end(), tile.begin() + 2, tile.end());              // without SOI
  return out;
}

JpegDecoder::JpegDecoder() : handle_(tjInitDecompress()) {
  if (!handle_) throw std::runtime_error("TurboJPEG: cannot create a decoder");
}

JpegDecoder::~JpegDecoder() { tjDestroy(handle_); }

namespace {

// The header's size, checked against what the caller expects and against the stream's length before any
// pixel is allocated; throws std::runtime_error.
void read_checked_header(tjhandle handle, std::span<const std::uint8_t> jpeg, int& width, int& height, std::uint64_t max_pixels) {
  int subsamp = 0, colorspace = 0;
  if (tjDecompressHeader3(handle, jpeg.data(), static_cast<unsigned long>(jpeg.size()), &width, &height, &subsamp, &colorspace) != 0)
    throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(handle));
  if (std::uint64_t(width) * std::uint64_t(height) > max_pixels)
    throw std::runtime_error("JPEG claims " + std::to_string(width) + "x" + std::to_string(height) + " texels, more than expected");
  // A stream smaller than any JPEG of its declared size is cut short or forged: refused before the
  // pixels are allocated (and decoded to grey).
  if (const auto header = read_image_header(jpeg); header && jpeg.size() < header->minimumFileBytes)
    throw std::runtime_error("JPEG claims " + std::to_string(width) + "x" + std::to_string(height) + " texels in " + std::to_string(jpeg.size()) +
                             " bytes, fewer than any JPEG that size holds");
}

// libjpeg's warnings (a cut or corrupt stream) stop the decode and are errors.
void decompress(tjhandle handle, std::span<const std::uint8_t> jpeg, std::uint8_t* out, int width, int height, int channels) {
  const int format = channels == 1 ? TJPF_GRAY : TJPF_RGB;
  if (tjDecompress2(handle, jpeg.data(), static_cast<unsigned long>(jpeg.size()), out, width, width * channels, height, format,
                    TJFLAG_ACCURATEDCT | TJFLAG_STOPONWARNING) != 0)
    throw std::runtime_error(std::string("TurboJPEG: ") + tjGetErrorStr2(handle));
}

}  // namespace

const std::vector<std::uint8_t>& JpegDecoder::decode(std::span<const std::uint8_t> jpeg, int channels, int& width, int& height, std::uint64_t max_pixels) {
  read_checked_header(handle_, jpeg, width, height, max_pixels);
  pixels_.resize(std::size_t(width) * std::size_t(height) * std::size_t(channels));
  decompress(handle_, jpeg, pixels_.data(), width, height, channels);
  return pixels_;
}

void JpegDecoder::read_size(std::span<const std::uint8_t> jpeg, int& width, int& height, std::uint64_t max_pixels) {
  read_checked_header(handle_, jpeg, width, height, max_pixels);
}

void JpegDecoder::check(std::span<const std::uint8_t> jpeg, int& width, int& height, std::uint64_t max_pixels) {
  read_checked_header(handle_, jpeg, width, height, max_pixels);
  const int w = (width + 7) / 8, h = (height + 7) / 8;  // TurboJPEG picks its 1/8 scale for this size
  pixels_.resize(std::size_t(w) * std::size_t(h) * 3);
  decompress(handle_, jpeg, pixels_.data(), w, h, 3);
}

std::uint64_t stream_fingerprint(std::span<const std::uint8_t> bytes) {
  const std::uint64_t hash = std::hash<std::string_view>{}(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return hash ^ (std::uint64_t(bytes.size()) * 0x9E3779B97F4A7C15ull);
}

std::vector<std::uint8_t> decode_jpeg(std::span<const std::uint8_t> jpeg, int channels, int& width, int& height, std::uint64_t max_pixels) {
  JpegDecoder decoder;
  decoder.decode(jpeg, channels, width, height, max_pixels);
  return decoder.take_pixels();
}

}  // namespace texmesh
