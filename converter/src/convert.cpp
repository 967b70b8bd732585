#include "texmesh/convert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "core_model.h"
#include "file_bytes.h"
#include "level_writer.h"
#include "lod_beside.h"
#include "material_maps.h"
#include "background_job.h"
#include "parallel.h"
#include "recorded_progress.h"
#include "worker_limit.h"
#include "texmesh/bundle_validation.h"
#include "texmesh/extension.h"
#include "scan_paths.h"
#include "staged_directory.h"
#include "texmesh/gltf_file.h"
#include "texmesh/reader_limits.h"
#include "texmesh/user_error.h"
#include "texmesh/tile_tables.h"
#include "texmesh/version.h"
#include "texture_tiles.h"
#include "tile_grid.h"
#include "gltf_builder.h"

#ifndef TEXMESH_VERSION
#define TEXMESH_VERSION "0.0.0"
#endif

namespace texmesh {
namespace fs = std::filesystem;
namespace {

// Which primitives show each texture, and whether any of their materials blends.
struct TextureUse {
  std::vector<std::size_t> primitives;
  bool blended = false;
};
std::vector<TextureUse> texture_uses(const Scan& scan) {
  std::vector<TextureUse> uses(scan.textures.size());
  for (std::size_t p = 0; p < scan.mesh.primitives.size(); ++p) {
    const Material& m = scan.materials[scan.mesh.primitives[p].material];
    if (m.baseColorTexture < 0 || std::size_t(m.baseColorTexture) >= uses.size()) continue;
    uses[std::size_t(m.baseColorTexture)].primitives.push_back(p);
    uses[std::size_t(m.baseColorTexture)].blended = uses[std::size_t(m.baseColorTexture)].blended || m.baseColorFactor[3] < 1.0f;
  }
  return uses;
}

// Image file stems from the source names, made unique within the bundle.
std::vector<std::string> image_stems(const Scan& scan) {
  std::vector<std::string> stems;
  for (const TextureImage& t : scan.textures) {
    std::string stem = file_safe_name(t.path.stem().string(), "");
    if (stem.empty() || stem == scan.name) stem = scan.name + "_texture";
    std::string unique = stem;
    for (int n = 2; std::find(stems.begin(), stems.end(), unique) != stems.end(); ++n) unique = stem + "_" + std::to_string(n);
    stems.push_back(unique);
  }
  return stems;
}

// Stores a tiled texture's tables as buffer views of the tables buffer and fills in their indices.
void store_tables(GltfBuilder& builder, int buffer, const TileTables& tables, TiledTexture& rec) {
  auto view = [&](const std::vector<std::uint8_t>& bytes) { return builder.add_view(buffer, bytes, 0); };
  rec.sizes = view(table_bytes(tables.sizes));
  rec.usedTiles = view(tables.used);
  for (std::size_t s = 0; s < rec.scales.size(); ++s) {
    rec.scales[s].featureCounts = view(table_bytes(tables.scales[s].featureCounts));
    rec.scales[s].gamma.totalSizes = view(table_bytes(tables.scales[s].totalSizes));
    rec.scales[s].gamma.qualities = view(tables.scales[s].qualities);
  }
  if (tables.rd && rec.rateDistortion) {
    RateDistortion& rd = *rec.rateDistortion;
    rd.distortions = view(table_bytes(tables.rd->distortions));
    rd.fallbackDistortions = view(table_bytes(tables.rd->fallbackDistortions));
    rd.lambda.values = view(table_bytes(tables.rd->lambdas));
    rd.lambda.totalSizes = view(table_bytes(tables.rd->totalSizes));
    rd.lambda.qualities = view(tables.rd->qualities);
  }
  if (tables.progressive && rec.progressive) {
    ProgressiveTiles& p = *rec.progressive;
    p.tileStrips = view(tables.progressive->tileStrips);
    p.scanSizes = view(table_bytes(tables.progressive->scanSizes));
    p.steps = view(table_bytes(tables.progressive->steps));
    p.stepDistortions = view(table_bytes(tables.progressive->stepDistortions));
  }
}

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * fraction);
  return buf;
}

// Reads the written bundle back and compares it with what was meant to be written.
void verify_bundle(const fs::path& core, const LodSet& lods, std::size_t fallback, bool draco) {
  const tinygltf::Model m = load_gltf(core);
  auto fail = [&](const std::string& what) { throw std::runtime_error(core.string() + ": written bundle does not read back: " + what); };
  const StreamingExtension ext = read_extension(m);
  if (ext.levels.size() != lods.levels.size() || std::size_t(ext.fallbackLevel) != fallback) fail("level records differ");
  const Level& shown = ext.levels[fallback];
  if (m.meshes.size() != 1 || m.meshes[0].primitives.size() != shown.primitives.size()) fail("mesh or primitive count differs");
  std::size_t triangles = 0;
  for (const auto& p : m.meshes[0].primitives) {
    // Draco primitives carry their own point sets; uncompressed ones share the level's vertex prefix.
    if (!draco && m.accessors[static_cast<std::size_t>(p.attributes.at("POSITION"))].count != shown.vertexCount) fail("vertex count differs");
    triangles += m.accessors[static_cast<std::size_t>(p.indices)].count / 3;
  }
  if (triangles != shown.triangleCount) fail("triangle count differs");
  for (const auto& image : m.images) {
    std::error_code ec;
    if (!image.uri.empty() && !fs::is_regular_file(core.parent_path() / image.uri, ec)) fail("image " + image.uri + " is missing");
  }
}

// A scan handed over in memory holds what a reader would have guaranteed: indices in range, one normal
// (and UV, colour) per vertex, materials and textures that exist, textures whose files are there.
void check_scan(const Scan& scan, const std::string& name) {
  auto fail = [&](const std::string& why) { throw InputError(name, 0, why); };
  const TriangleMesh& m = scan.mesh;
  const std::size_t n = m.vertexCount();
  if (m.positions.size() != 3 * n || m.normals.size() != 3 * n) fail("the mesh needs 3 position and 3 normal floats per vertex");
  if (!m.texcoords.empty() && m.texcoords.size() != 2 * n) fail("the mesh has texture coordinates, but not 2 per vertex");
  if (!m.colors.empty() && m.colors.size() != 3 * n) fail("the mesh has colours, but not 3 per vertex");
  for (float v : m.positions)
    if (!std::isfinite(v)) fail("a position is not finite");
  if (m.triangleCount() == 0) fail("the mesh has no triangles");
  for (std::size_t p = 0; p < m.primitives.size(); ++p) {
    if (m.primitives[p].material >= scan.materials.size()) fail("primitive " + std::to_string(p) + " names a material that does not exist");
    if (m.primitives[p].indices.size() % 3) fail("primitive " + std::to_string(p) + " is not a triangle list");
    for (std::uint32_t i : m.primitives[p].indices)
      if (i >= n) fail("primitive " + std::to_string(p) + " uses vertex " + std::to_string(i) + " of " + std::to_string(n));
  }
  for (const Material& mat : scan.materials) {
    if (mat.baseColorTexture >= int(scan.textures.size()) || mat.baseColorTexture < -1) fail("material '" + mat.name + "' names a texture that does not exist");
    for (int map : {mat.normalTexture, mat.occlusionTexture, mat.metallicRoughnessTexture, mat.emissiveTexture})
      if (map >= int(scan.mapImages.size()) || map < -1) fail("material '" + mat.name + "' names a map image that does not exist");
    if (!std::isfinite(mat.normalScale) || !(mat.occlusionStrength >= 0.0f && mat.occlusionStrength <= 1.0f))
      fail("material '" + mat.name + "' has a normal scale that is not finite or an occlusion strength outside 0..1");
  }
  for (const auto* images : {&scan.textures, &scan.mapImages})
    for (const TextureImage& t : *images) {
      std::error_code ec;
      if (!fs::is_regular_file(t.path, ec) || t.width <= 0 || t.height <= 0) fail("texture '" + t.path.string() + "' is not a probed image file (see probe_image)");
    }
  if (!(scan.textures.empty() && scan.mapImages.empty()) && m.texcoords.empty()) fail("the scan has textures but the mesh has no texture coordinates");
  if (scan.name.empty() || scan.name != file_safe_name(scan.name, "")) fail("the scan's name '" + scan.name + "' is not a file-name-safe stem");
}

ConvertResult write_bundle(StagedDirectory& staged, const Scan& scan, const ConvertOptions& options, Progress& progress, const fs::path& embedded_images);

}  // namespace

ConvertResult convert(const ConvertOptions& options, Progress& progress) {
  check_convert_options(options);
  StagedDirectory staged(options.outputDir, options.force);  // refuses a non-empty target before any work
  // Images a glTF embeds become files here for the tiler, and leave before the bundle is checked.
  const fs::path embedded_images = staged.path() / ".embedded-images";
  const Scan scan = read_scan(options.input, options.read, progress, embedded_images);
  return write_bundle(staged, scan, options, progress, embedded_images);
}

ConvertResult convert_scan(const Scan& scan, const ConvertOptions& options, Progress& progress) {
  ConvertOptions checked = options;
  if (checked.input.empty()) checked.input = scan.name;  // names the scan in messages
  check_convert_options(checked);
  check_scan(scan, checked.input.string());
  StagedDirectory staged(options.outputDir, options.force);
  return write_bundle(staged, scan, checked, progress, {});
}

namespace {

ConvertResult write_bundle(StagedDirectory& staged, const Scan& scan, const ConvertOptions& options, Progress& progress, const fs::path& embedded_images) {
  // Checked before the work, not found by the read-back after it.
  if (scan.mesh.primitives.size() > kMaxLevelPrimitives)
    throw InputError(options.input.string(), 0,
                     "uses " + std::to_string(scan.mesh.primitives.size()) + " materials; a bundle holds at most " + std::to_string(kMaxLevelPrimitives) +
                         " (one glTF primitive each)");
  std::uint64_t texels = 0;
  for (const TextureImage& t : scan.textures) texels += std::uint64_t(t.width) * std::uint64_t(t.height);
  if (scan.textures.size() > kMaxTiledTextures || texels > kMaxBundleTexels)
    throw InputError(options.input.string(), 0,
                     "uses " + std::to_string(scan.textures.size()) + " textures of " + std::to_string(texels) + " texels in all; a bundle holds at most " +
                         std::to_string(kMaxTiledTextures) + " textures and " + std::to_string(kMaxBundleTexels) + " texels");
  for (const TextureImage& t : scan.textures) (void)plan_tile_grid(t.width, t.height, options.tiles.grid);  // a grid too fine for a texture

  // The texture work that needs no levels (decoding, the ladder, the fallback) runs beside the level
  // chain from where its decimation keeps one core busy: the ladder on one core until the levels are
  // done, then on all. On that core the chain's measurement of each saved level goes first (urgent
  // turns of the ladder's limit): a level left waiting behind the ladder is waited for after decimation.
  // (Started beside the scale space it only slows that down, both being bound by memory; given every
  // core at once it slows decimation by a third.)
  const std::vector<TextureUse> uses = texture_uses(scan);
  const std::vector<std::string> stems = image_stems(scan);
  std::vector<TextureDraft> drafts(scan.textures.size());
  const int cores = hardware_threads(options.tiles.threads);
  WorkerLimit ladder_workers(1);
  const bool texture_beside = !scan.textures.empty() && cores > 1;  // else decimation gets every core
  auto draft_textures = [&](Progress& to, WorkerLimit* limit) {
    for (std::size_t t = 0; t < scan.textures.size(); ++t)
      drafts[t] = draft_texture(scan.textures[t], scan.mesh, uses[t].primitives, uses[t].blended, options.tiles, staged.path(), stems[t],
                                "tiles/" + std::to_string(t), to, limit);
  };
  RecordedProgress beside;
  BackgroundJob drafting;  // declared before the levels: on an error it is stopped and joined last
  LodSet lods;
  try {
    lods = build_lods_beside(
        scan.mesh, options.lod, progress,
        [&] {
          if (texture_beside) drafting.start([&] { draft_textures(beside, &ladder_workers); });
        },
        texture_beside ? &ladder_workers : nullptr);
    if (drafting.started()) {
      ladder_workers.set(cores);
      progress.begin("waiting for the texture work beside the levels", 0);
      drafting.wait(progress);  // the user's Ctrl-C still stops it within a tenth of a second
      progress.end();
    }
  } catch (...) {
    beside.ask_to_stop();
    ladder_workers.set(cores);  // a worker waiting for its turn sees the stop
    throw;
  }
  if (drafting.started()) {
    beside.hand_over(progress);
    drafting.rethrow_failure();
  } else {
    draft_textures(progress, nullptr);
  }
  if (options.meshopt) match_meshopt_rotation(lods);
  std::size_t fallback = static_cast<std::size_t>(std::max(0, options.fallbackLevel));
  if (fallback >= lods.levels.size()) {
    progress.notice("fallbackLevel " + std::to_string(options.fallbackLevel) + " asked for, but the scan has " +
                    std::to_string(lods.levels.size()) + " level(s); the core shows the finest");
    fallback = lods.levels.size() - 1;
  }
  if (lods.levels.size() > 1 && !options.lod.targets.empty()) {
    const double reached = double(lods.levels.front().triangleCount) / double(scan.mesh.triangleCount());
    const double wanted = *std::min_element(options.lod.targets.begin(), options.lod.targets.end());
    if (reached > wanted * 1.05)
      progress.notice("the coarsest level keeps " + percent(reached) + " of the triangles (" + percent(wanted) +
                      " asked for): UV seams, boundaries and the error bound allow no more removals");
  } else if (lods.levels.size() == 1 && !options.lod.targets.empty()) {
    progress.notice("no coarser level could be made (the mesh is too small or every removal is refused); the bundle has the original level only");
  }
  std::vector<std::uint32_t> primitive_materials;
  for (const Primitive& p : scan.mesh.primitives) primitive_materials.push_back(p.material);

  // Texture tiles, their tables and the core's reduced JPEG, texture by texture.
  std::vector<ExportedImage> images;
  std::vector<TextureTiling> tilings;
  for (std::size_t t = 0; t < scan.textures.size(); ++t) {
    tilings.push_back(finish_texture(std::move(drafts[t]), lods, uses[t].primitives, options.tiles, staged.path(), stems[t], progress));
    ExportedImage image{tilings.back().fallbackFile, "image/jpeg", {}};
    if (options.glb) {  // the image goes inside the GLB, not beside it
      const fs::path file = staged.path() / image.fileName;
      image.embedded = read_whole_file(file);
      fs::remove(file);
    }
    images.push_back(std::move(image));
  }
  if (options.tiles.mapSize > 0) {
    std::vector<ExportedImage> maps = export_material_maps(scan, options.tiles.mapSize, staged.path(), options.glb, progress);
    images.insert(images.end(), std::make_move_iterator(maps.begin()), std::make_move_iterator(maps.end()));
  } else if (!scan.mapImages.empty()) {
    progress.notice(std::to_string(scan.mapImages.size()) + " material map image(s) left out (tiles.mapSize is 0)");
  }
  if (!embedded_images.empty()) fs::remove_all(embedded_images);

  progress.begin("writing glTF", 0);
  CoreModelOptions core;
  core.binUri = options.glb ? "" : scan.name + ".bin";
  core.doubleSided = options.doubleSided;
  core.generator = generator_name();
  core.draco = options.draco;
  const TriangleMesh core_mesh = level_mesh(lods, fallback, primitive_materials);
  tinygltf::Model model = build_core_model(scan, core_mesh, images, core);
  StreamingExtension ext;
  ext.mesh = 0;
  ext.fallbackLevel = static_cast<int>(fallback);
  LevelDataOptions level_data;
  level_data.meshopt = options.meshopt;
  ext.levels = add_level_data(model, lods, primitive_materials, scan.name, level_data);
  if (!tilings.empty()) {
    GltfBuilder builder(model);
    ext.tables = builder.add_buffer(scan.name + ".tables.bin");
    for (std::size_t t = 0; t < tilings.size(); ++t) {
      TiledTexture rec = tilings[t].record;
      rec.texture = static_cast<int>(t);
      store_tables(builder, ext.tables, tilings[t].tables, rec);
      ext.textures.push_back(std::move(rec));
    }
  }
  write_extension(model, ext);
  const fs::path core_file = staged.path() / (scan.name + (options.glb ? ".glb" : ".gltf"));
  save_gltf(model, core_file, options.glb);
  progress.end();

  progress.begin("checking the written bundle", 0);
  verify_bundle(core_file, lods, fallback, options.draco);
  // Every rule of the spec, tiles decoded: a bundle that breaks one is a bug here, never moved into place.
  // A tile read back byte for byte as the ladder decoded it is not decoded again.
  ValidationOptions every_rule{true, [&](std::size_t tiles) { progress.advance(tiles); }};
  for (const TextureTiling& tiling : tilings)
    for (std::uint64_t f : tiling.decodedStreams)
      if (f) every_rule.decodedBefore.push_back(f);
  const ValidationResult checked = validate_bundle(core_file, every_rule);
  if (!checked.violations.empty()) {
    const Violation& v = checked.violations.front();
    throw std::runtime_error(core_file.filename().string() + ": the written bundle breaks rule " + std::to_string(v.rule) + " at " +
                             (v.pointer.empty() ? "(document)" : v.pointer) + ": " + v.message + " (" + std::to_string(checked.violations.size()) +
                             " violation(s); nothing was written)");
  }
  progress.end();

  ConvertResult result;
  for (const auto& entry : fs::recursive_directory_iterator(staged.path()))
    if (entry.is_regular_file())
      // lexically: the iterator's paths are under staged.path() already, and fs::relative would resolve
      // both through every symbolic link, component by component, for each of thousands of files.
      result.files.push_back({entry.path().lexically_relative(staged.path()).string(), entry.file_size()});
  std::sort(result.files.begin(), result.files.end(), [](const BundleFile& a, const BundleFile& b) { return a.name < b.name; });
  staged.commit();
  result.coreFile = staged.target() / core_file.filename();
  result.vertices = scan.mesh.vertexCount();
  result.triangles = scan.mesh.triangleCount();
  result.materials = scan.materials.size();
  result.textures = scan.textures.size();
  result.levels = lods.levels.size();
  result.coreTriangles = core_mesh.triangleCount();
  return result;
}

}  // namespace

}  // namespace texmesh
