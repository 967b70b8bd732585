#include "texmesh/convert.h"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "core_model.h"
#include "staged_directory.h"
#include "texmesh/gltf_file.h"
#include "texmesh/user_error.h"
#include "texture_export.h"

#ifndef TEXMESH_VERSION
#define TEXMESH_VERSION "0.0.0"
#endif

namespace texmesh {
namespace fs = std::filesystem;
namespace {

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Image file stems from the source names, made unique within the bundle.
std::vector<std::string> image_stems(const Scan& scan) {
  std::vector<std::string> stems;
  for (const TextureImage& t : scan.textures) {
    std::string stem;
    for (char c : t.path.stem().string()) stem += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    if (stem.empty() || stem == scan.name) stem = scan.name + "_texture";
    std::string unique = stem;
    for (int n = 2; std::find(stems.begin(), stems.end(), unique) != stems.end(); ++n) unique = stem + "_" + std::to_string(n);
    stems.push_back(unique);
  }
  return stems;
}

// Reads the written bundle back and compares it with what was meant to be written.
void verify_bundle(const fs::path& core, const Scan& scan) {
  const tinygltf::Model m = load_gltf(core);
  auto fail = [&](const std::string& what) { throw std::runtime_error(core.string() + ": written bundle does not read back: " + what); };
  if (m.meshes.size() != 1 || m.meshes[0].primitives.size() != scan.mesh.primitives.size()) fail("mesh or primitive count differs");
  std::size_t triangles = 0;
  for (const auto& p : m.meshes[0].primitives) {
    if (m.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))].count != scan.mesh.vertexCount()) fail("vertex count differs");
    triangles += m.accessors[static_cast<std::size_t>(p.indices)].count / 3;
  }
  if (triangles != scan.mesh.triangleCount()) fail("triangle count differs");
  for (const auto& image : m.images) {
    std::error_code ec;
    if (!image.uri.empty() && !fs::is_regular_file(core.parent_path() / image.uri, ec)) fail("image " + image.uri + " is missing");
  }
}

}  // namespace

std::string generator_name() { return std::string("texmesh-gltf ") + TEXMESH_VERSION; }

ConvertResult convert(const ConvertOptions& options, Progress& progress) {
  StagedDirectory staged(options.outputDir, options.force);  // refuses a non-empty target before any work
  const Scan scan = read_obj(options.input, options.read, progress);

  progress.begin("textures", scan.textures.size());
  std::vector<ExportedImage> images;
  const std::vector<std::string> stems = image_stems(scan);
  for (std::size_t i = 0; i < scan.textures.size(); ++i) {
    images.push_back(export_texture(scan.textures[i], staged.path(), stems[i]));
    if (options.glb) {  // the image goes inside the GLB, not beside it
      const fs::path file = staged.path() / images.back().fileName;
      images.back().embedded = read_bytes(file);
      fs::remove(file);
    }
    progress.advance(i + 1);
  }
  progress.end();

  progress.begin("writing glTF", 0);
  CoreModelOptions core;
  core.binUri = options.glb ? "" : scan.name + ".bin";
  core.doubleSided = options.doubleSided;
  core.generator = generator_name();
  const tinygltf::Model model = build_core_model(scan, images, core);
  const fs::path core_file = staged.path() / (scan.name + (options.glb ? ".glb" : ".gltf"));
  save_gltf(model, core_file, options.glb);
  progress.end();

  progress.begin("checking the written bundle", 0);
  verify_bundle(core_file, scan);
  progress.end();

  ConvertResult result;
  for (const auto& entry : fs::recursive_directory_iterator(staged.path()))
    if (entry.is_regular_file())
      result.files.push_back({fs::relative(entry.path(), staged.path()).string(), entry.file_size()});
  std::sort(result.files.begin(), result.files.end(), [](const BundleFile& a, const BundleFile& b) { return a.name < b.name; });
  staged.commit();
  result.coreFile = staged.target() / core_file.filename();
  result.vertices = scan.mesh.vertexCount();
  result.triangles = scan.mesh.triangleCount();
  result.materials = scan.materials.size();
  result.textures = scan.textures.size();
  return result;
}

}  // namespace texmesh
