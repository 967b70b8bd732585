// Built into the texmesh-convert module: the formats it does not read itself come from the texmesh-images
// module (cli/images_module.h), loaded once, on the first texture that needs it.
#include <mutex>
#include <stdexcept>

#include "images_module.h"
#include "module_loader.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

const cli::OtherImageFunctions& other_image_functions(const std::filesystem::path& image) {
  static std::once_flag once;
  static const cli::OtherImageFunctions* functions = nullptr;
  static std::string problem;
  std::call_once(once, [] {
    try {
      functions = static_cast<const cli::OtherImageFunctions*>(
          cli::load_module_entry(TEXMESH_IMAGES_MODULE, "texmesh_other_image_functions", "image formats"));
    } catch (const std::runtime_error& e) {
      problem = e.what();
    }
  });
  if (!functions)
    throw InputError(image.string(), 0, "is not a JPEG or PNG the converter reads itself (8-bit grey or colour JPEG, any PNG), and the reader of other formats is missing (" +
                         problem + ")");
  return *functions;
}

}  // namespace

TextureImage probe_other_image(const std::filesystem::path& path) { return other_image_functions(path).probe(path); }

Pixels load_other_image(const TextureImage& image) { return other_image_functions(image.path).load(image); }

}  // namespace texmesh
