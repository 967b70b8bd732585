// The formats image_io.cpp does not read itself, through OpenImageIO (other_image_formats.h).
#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <cstdio>
#include <memory>

#include "other_image_formats.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// The codecs under OpenImageIO report a broken file on stderr by themselves, before OpenImageIO returns
// its error; that would break the promise of one error line. Their words are captured instead and
// become part of our message.
class CapturedStderr {
 public:
  CapturedStderr() : file_(std::tmpfile()) {
    std::fflush(stderr);
    saved_ = dup(2);
    if (file_ && saved_ >= 0) dup2(fileno(file_), 2);
  }
  ~CapturedStderr() { restore(); }
  std::string text() {
    restore();
    std::string out;
    if (!file_) return out;
    std::rewind(file_);
    char buf[512];
    while (std::fgets(buf, sizeof buf, file_)) out += buf;
    std::fclose(file_);
    file_ = nullptr;
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    const auto nl = out.rfind('\n');
    return nl == std::string::npos ? out : out.substr(nl + 1);  // the last message says most
  }

 private:
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    dup2(saved_, 2);
    close(saved_);
    saved_ = -1;
  }
  std::FILE* file_;
  int saved_ = -1;
};

// One line is enough for the user.
std::string first_line(std::string e) {
  const auto nl = e.find('\n');
  if (nl != std::string::npos) e = e.substr(0, nl);
  while (!e.empty() && (e.back() == '\r' || e.back() == ' ')) e.pop_back();
  return e;
}

std::string oiio_error(const std::string& fallback) {
  const std::string e = first_line(OIIO::geterror());
  return e.empty() ? fallback : e;
}

// Opens an image with its colour as stored: OpenImageIO multiplies RGB by alpha on reading unless told the
// caller wants unassociated alpha, and glTF shows a texture's stored RGB (alpha only blends or masks).
std::unique_ptr<OIIO::ImageInput> open_as_stored(const std::filesystem::path& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  return OIIO::ImageInput::open(path.string(), &config);
}

}  // namespace

TextureImage probe_other_image(const std::filesystem::path& path) {
  CapturedStderr library_messages;
  auto in = open_as_stored(path);
  if (!in) {
    const std::string said = library_messages.text();
    throw InputError(path.string(), 0, "cannot read image: " + oiio_error(said.empty() ? "unknown format" : said));
  }
  library_messages.text();
  const OIIO::ImageSpec& spec = in->spec();
  TextureImage image;
  image.path = path;
  image.format = in->format_name();
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.bitsPerChannel = static_cast<int>(spec.format.size() * 8);
  in->close();
  return image;
}

Pixels load_other_image(const TextureImage& image) {
  CapturedStderr library_messages;
  auto in = open_as_stored(image.path);
  if (!in) throw InputError(image.path.string(), 0, "cannot read image: " + oiio_error("unknown format"));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width != image.width || spec.height != image.height || spec.nchannels != image.channels)
    throw InputError(image.path.string(), 0, "image changed while it was being read");
  Pixels px;
  px.width = spec.width;
  px.height = spec.height;
  px.channels = spec.nchannels;
  px.data.resize(std::size_t(px.width) * std::size_t(px.height) * std::size_t(px.channels));
  // A file cut short decodes "successfully" with the missing rows grey; the decoders say so only as a
  // warning (libjpeg's "Premature end of JPEG file", libpng's "Read Error"), which is an error here.
  const bool read = in->read_image(0, 0, 0, px.channels, OIIO::TypeDesc::UINT8, px.data.data());
  const std::string said = library_messages.text();
  const std::string oiio = in->has_error() ? in->geterror() : std::string();
  const bool cut_short = said.find("Premature end") != std::string::npos || said.find("Corrupt") != std::string::npos ||
                         said.find("Read Error") != std::string::npos || said.find("truncated") != std::string::npos;
  if (!read || !oiio.empty() || cut_short)
    throw InputError(image.path.string(), 0, "corrupt or truncated image: " + first_line(!oiio.empty() ? oiio : !said.empty() ? said : oiio_error("unreadable")));
  in->close();
  return px;
}

}  // namespace texmesh
