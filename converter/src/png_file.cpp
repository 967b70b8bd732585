#include "png_file.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <string>
#include <vector>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// libpng reports errors by longjmp. Everything with a destructor lives in this struct, outside the frame
// that calls setjmp, so a jump skips no C++ clean-up; the error's words are kept for our one line.
struct PngSession {
  std::FILE* file = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  bool writing = false;
  std::string error;
  std::vector<png_bytep> rows;
  ~PngSession() {
    if (writing) png_destroy_write_struct(&png, &info);
    else png_destroy_read_struct(&png, &info, nullptr);
    if (file) std::fclose(file);
  }
};

void on_error(png_structp png, png_const_charp message) {
  static_cast<PngSession*>(png_get_error_ptr(png))->error = message;
  png_longjmp(png, 1);
}
// Warnings concern ancillary chunks (a colour profile libpng distrusts, a bad text chunk); the pixels are whole.
void on_warning(png_structp, png_const_charp) {}

void open_for_reading(PngSession& s, const std::filesystem::path& path) {
  s.file = std::fopen(path.c_str(), "rb");
  if (!s.file) throw InputError(path.string(), 0, "cannot open image");
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) throw std::bad_alloc();
}

// Reads the header and sets the transforms that give 8-bit channels as stored; false on a libpng error.
bool read_header(PngSession& s, TextureImage& image) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_init_io(s.png, s.file);
  png_read_info(s.png, s.info);
  image.bitsPerChannel = png_get_bit_depth(s.png, s.info) > 8 ? 16 : 8;  // depths below 8 widen to 8, as OpenImageIO says
  png_set_expand(s.png);    // palette -> RGB, grey below 8 bits -> 8, tRNS -> an alpha channel
  png_set_scale_16(s.png);  // 16 -> 8 bits, rounded
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  image.width = static_cast<int>(png_get_image_width(s.png, s.info));
  image.height = static_cast<int>(png_get_image_height(s.png, s.info));
  image.channels = png_get_channels(s.png, s.info);
  return true;
}

bool read_rows(PngSession& s) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_read_image(s.png, s.rows.data());
  return true;
}

bool write_rows(PngSession& s, const Pixels& pixels) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  static const int color_type[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_init_io(s.png, s.file);
  png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(pixels.width), static_cast<png_uint_32>(pixels.height), 8,
               color_type[pixels.channels], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(s.png, s.info);
  png_write_image(s.png, s.rows.data());
  png_write_end(s.png, nullptr);
  return true;
}

}  // namespace

TextureImage probe_png(const std::filesystem::path& path) {
  PngSession s;
  open_for_reading(s, path);
  TextureImage image;
  image.path = path;
  image.format = "png";
  if (!read_header(s, image)) throw InputError(path.string(), 0, "cannot read image: " + s.error);
  return image;
}

Pixels load_png(const TextureImage& image) {
  PngSession s;
  open_for_reading(s, image.path);
  TextureImage now;
  if (!read_header(s, now)) throw InputError(image.path.string(), 0, "corrupt or truncated image: " + s.error);
  if (now.width != image.width || now.height != image.height || now.channels != image.channels)
    throw InputError(image.path.string(), 0, "image changed while it was being read");
  Pixels px{image.width, image.height, image.channels, {}};
  const std::size_t stride = std::size_t(px.width) * std::size_t(px.channels);
  px.data.resize(stride * std::size_t(px.height));
  s.rows.resize(std::size_t(px.height));
  for (std::size_t y = 0; y < s.rows.size(); ++y) s.rows[y] = px.data.data() + y * stride;
  if (!read_rows(s)) throw InputError(image.path.string(), 0, "corrupt or truncated image: " + s.error);
  return px;
}

void write_png(const std::filesystem::path& path, const Pixels& pixels) {
  if (pixels.channels < 1 || pixels.channels > 4 || pixels.width <= 0 || pixels.height <= 0 ||
      pixels.data.size() < std::size_t(pixels.width) * std::size_t(pixels.height) * std::size_t(pixels.channels))
    throw std::invalid_argument("write_png: " + std::to_string(pixels.width) + "x" + std::to_string(pixels.height) + " pixels of " +
                                std::to_string(pixels.channels) + " channels");
  PngSession s;
  s.writing = true;
  s.file = std::fopen(path.c_str(), "wb");
  if (!s.file) throw UserError(path.string() + ": cannot write PNG: cannot create the file");
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s, on_error, on_warning);
  if (s.png) s.info = png_create_info_struct(s.png);
  if (!s.info) throw std::bad_alloc();
  const std::size_t stride = std::size_t(pixels.width) * std::size_t(pixels.channels);
  s.rows.resize(std::size_t(pixels.height));
  // libpng takes non-const rows for writing too; it does not change them.
  for (std::size_t y = 0; y < s.rows.size(); ++y) s.rows[y] = const_cast<png_bytep>(pixels.data.data() + y * stride);
  const bool written = write_rows(s, pixels);
  const bool closed = std::fclose(s.file) == 0;
  s.file = nullptr;
  if (!written || !closed) throw UserError(path.string() + ": cannot write PNG: " + (written ? std::string("the disk refused the file") : s.error));
}

}  // namespace texmesh
