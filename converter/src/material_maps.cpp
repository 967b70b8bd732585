#include "material_maps.h"

#include <string>

#include "scan_paths.h"
#include "texmesh/durable_write.h"
#include "texmesh/image_io.h"
#include "texmesh/jpeg_codec.h"
#include "texture_tiles.h"

namespace texmesh {

namespace {
// A map's errors show as lighting (a normal map's blocks as bumps), so it gets more bits than the
// fallback colour texture does.
constexpr int kMapQuality = 90;
}  // namespace

std::vector<ExportedImage> export_material_maps(const Scan& scan, int max_side, const std::filesystem::path& bundle, bool embed, Progress& progress) {
  std::vector<ExportedImage> out;
  if (scan.mapImages.empty()) return out;
  progress.begin("material maps", scan.mapImages.size());
  JpegEncoder encoder;
  for (std::size_t i = 0; i < scan.mapImages.size(); ++i) {
    const Pixels px = resize_to_fit(opaque_pixels(load_pixels(scan.mapImages[i])), max_side);
    ExportedImage image;
    image.mimeType = "image/jpeg";
    const std::string stem = file_safe_name(scan.mapImages[i].path.stem().string(), "map");
    image.fileName = "maps/" + std::to_string(i) + "_" + stem + ".jpg";  // the index keeps two maps of one name apart
    const std::vector<std::uint8_t> jpeg =
        encoder.encode({px.data.data(), px.width, px.height, px.width * px.channels, px.channels}, kMapQuality, Chroma::Full);
    if (embed) {
      image.embedded = jpeg;
    } else {
      std::filesystem::create_directories(bundle / "maps");
      write_file_durably(bundle / image.fileName, jpeg);
    }
    out.push_back(std::move(image));
    progress.advance(i + 1);
  }
  progress.end();
  return out;
}

}  // namespace texmesh
