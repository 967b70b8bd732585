#include "texmesh/image_io.h"

#include <algorithm>
#include <fstream>
#include <span>

#include "other_image_formats.h"
#include "png_file.h"
#include "texmesh/image_header.h"
#include "texmesh/jpeg_codec.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path, std::size_t at_most) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes(at_most);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

// Who decodes a file, decided from its first bytes alike when probing and when loading. TurboJPEG
// takes what a tile's decoder takes (8-bit grey and YCbCr or RGB colour), libpng every PNG; CMYK and
// 12-bit JPEG and every other format go to the general reader.
enum class Reader { TurboJpeg, Libpng, Other };

// The first 64 KiB hold a PNG's header and most JPEGs' frame header; for a JPEG whose metadata (EXIF
// thumbnails, a colour profile in many APP2 segments) pushes the frame header further, up to 16 MiB are
// searched (no more: a hostile file of gigabytes is not read into memory here).
std::optional<ImageHeader> header_of(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> head = read_bytes(path, 64 * 1024);
  auto header = read_image_header(head);
  const bool jpeg = head.size() >= 2 && head[0] == 0xFF && head[1] == 0xD8;
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  constexpr std::uint64_t kMetadataSearch = 16 << 20;
  if (!header && jpeg && !ec && size > head.size())
    header = read_image_header(read_bytes(path, static_cast<std::size_t>(std::min(size, kMetadataSearch))));
  return header;
}

Reader reader_of(const std::optional<ImageHeader>& header) {
  if (!header) return Reader::Other;
  if (header->mimeType == "image/png") return Reader::Libpng;
  if (header->bitsPerChannel == 8 && (header->channels == 1 || header->channels == 3)) return Reader::TurboJpeg;
  return Reader::Other;
}

Pixels load_jpeg(const TextureImage& image) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(image.path, ec);
  if (ec) throw InputError(image.path.string(), 0, "cannot read image: " + ec.message());
  const std::vector<std::uint8_t> bytes = read_bytes(image.path, static_cast<std::size_t>(size));
  Pixels px;
  px.channels = image.channels;
  try {
    px.data = decode_jpeg(bytes, image.channels, px.width, px.height, std::uint64_t(image.width) * std::uint64_t(image.height));
  } catch (const std::runtime_error& e) {
    // TurboJPEG stops on libjpeg's warnings too ("Premature end of JPEG file"): a file cut short is an error.
    throw InputError(image.path.string(), 0, std::string("corrupt or truncated image: ") + e.what());
  }
  if (px.width != image.width || px.height != image.height) throw InputError(image.path.string(), 0, "image changed while it was being read");
  return px;
}

// A PNG or JPEG whose declared size needs more bytes than the file has is cut short or forged: refused
// before anything decodes it (a 1.5 KB JPEG claiming 16000x16000 took 100 s and 1.6 GB to decode to grey).
void check_declared_size_fits_file(const std::filesystem::path& path, const std::optional<ImageHeader>& header) {
  std::error_code ec;
  const std::uint64_t bytes = std::filesystem::file_size(path, ec);
  if (!header || ec || bytes >= header->minimumFileBytes) return;
  throw InputError(path.string(), 0,
                   "image claims " + std::to_string(header->width) + "x" + std::to_string(header->height) + " pixels in " +
                       std::to_string(bytes) + " bytes, where any " + header->mimeType.substr(6) + " of that size needs " +
                       std::to_string(header->minimumFileBytes) + ": the file is cut short or lies about its size");
}

}  // namespace

TextureImage probe_image(const std::filesystem::path& path, const std::string& referrer, std::uint64_t line,
                         const ImageLimits& limits) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(referrer, line, "texture '" + path.string() + "' not found");
  const auto header = header_of(path);
  check_declared_size_fits_file(path, header);  // before a reader meets the missing bytes with a vaguer error
  TextureImage image;
  switch (reader_of(header)) {
    case Reader::TurboJpeg: image = TextureImage{path, "jpeg", header->width, header->height, header->channels, 8}; break;
    case Reader::Libpng: image = probe_png(path); break;
    case Reader::Other: image = probe_other_image(path); break;
  }
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0) throw InputError(path.string(), 0, "image has no pixels");
  if (image.width > limits.maxSide || image.height > limits.maxSide ||
      std::uint64_t(image.width) * std::uint64_t(image.height) > limits.maxPixels)
    throw InputError(path.string(), 0,
                     "image claims " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " pixels, more than the limit of " + std::to_string(limits.maxSide) + " per side and " +
                         std::to_string(limits.maxPixels) + " in all");
  if (image.channels > 4)
    throw InputError(path.string(), 0, "image has " + std::to_string(image.channels) + " channels; at most 4 are supported");
  return image;
}

Pixels load_pixels(const TextureImage& image) {
  switch (reader_of(header_of(image.path))) {
    case Reader::TurboJpeg: return load_jpeg(image);
    case Reader::Libpng: return load_png(image);
    case Reader::Other: break;
  }
  return load_other_image(image);
}

}  // namespace texmesh
