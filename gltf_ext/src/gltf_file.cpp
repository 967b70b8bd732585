#include "texmesh/gltf_file.h"

#include <fstream>

#include "texmesh/user_error.h"

namespace texmesh {
namespace {

// Keeps the image's bytes reference but decodes nothing.
bool skip_image_decoding(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

std::string first_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const auto nl = s.find('\n');
  return nl == std::string::npos ? s : s.substr(0, nl);
}

}  // namespace

tinygltf::Model load_gltf(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw UserError(path.string() + ": file not found");
  char magic[4] = {};
  std::ifstream(path, std::ios::binary).read(magic, 4);
  const bool glb = std::string(magic, 4) == "glTF";
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image_decoding, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = glb ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                      : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  if (!ok) throw UserError(path.string() + ": cannot read glTF: " + first_line(err.empty() ? warn : err));
  return model;
}

void save_gltf(const tinygltf::Model& model, const std::filesystem::path& path, bool glb) {
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(nullptr, nullptr);  // images are files we already placed
  if (!writer.WriteGltfSceneToFile(&model, path.string(), false, false, !glb, glb))
    throw UserError(path.string() + ": cannot write glTF");
}

}  // namespace texmesh
