#include "texture_export.h"

#include <fstream>
#include <iterator>

#include "texmesh/image_io.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

// A JPEG without the segments glTF validators flag (EXIF orientation, ICC profiles, Photoshop data,
// comments): APP1, APP2, APP13 and COM are dropped, entropy-coded data is copied untouched.
std::vector<std::uint8_t> strip_jpeg_metadata(const std::vector<std::uint8_t>& in) {
  if (in.size() < 4 || in[0] != 0xFF || in[1] != 0xD8) return in;
  std::vector<std::uint8_t> out(in.begin(), in.begin() + 2);
  std::size_t at = 2;
  while (at + 4 <= in.size() && in[at] == 0xFF) {
    const std::uint8_t marker = in[at + 1];
    if (marker == 0xDA) break;  // start of scan: the rest is image data
    const std::size_t length = (std::size_t(in[at + 2]) << 8) | in[at + 3];
    if (length < 2 || at + 2 + length > in.size()) return in;  // not a layout we understand: keep as is
    const bool drop = marker == 0xE1 || marker == 0xE2 || marker == 0xED || marker == 0xFE;
    if (!drop) out.insert(out.end(), in.begin() + std::ptrdiff_t(at), in.begin() + std::ptrdiff_t(at + 2 + length));
    at += 2 + length;
  }
  out.insert(out.end(), in.begin() + std::ptrdiff_t(at), in.end());
  return out;
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw UserError(path.string() + ": cannot write texture");
}

}  // namespace

ExportedImage export_texture(const TextureImage& image, const fs::path& folder, const std::string& stem) {
  const Pixels pixels = load_pixels(image);  // proves the file decodes before we ship it
  ExportedImage out;
  out.width = image.width;
  out.height = image.height;
  if (image.format == "jpeg" && image.bitsPerChannel == 8) {
    // JPEG stays JPEG byte for byte in its image data; re-encoding would lose quality.
    out.fileName = stem + ".jpg";
    out.mimeType = "image/jpeg";
    std::ifstream in(image.path, std::ios::binary);
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    write_bytes(folder / out.fileName, strip_jpeg_metadata(bytes));
    return out;
  }
  // Everything else becomes a plain 8-bit PNG: lossless, and free of colour-space and gamma chunks.
  out.fileName = stem + ".png";
  out.mimeType = "image/png";
  write_png(folder / out.fileName, pixels);
  return out;
}

}  // namespace texmesh
