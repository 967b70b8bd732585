#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "commands.h"
#include "conversion_heap.h"
#include "convert_module.h"
#include "terminal_progress.h"
#include "texmesh/convert.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

// "0.5,0.25" -> {0.5, 0.25}; "none" -> {}. The ranges are checked by the library (lod.targets).
std::vector<double> parse_level_targets(const std::string& text) {
  if (text == "none") return {};
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') throw UserError("--levels: '" + item + "' is not a number (e.g. --levels 0.5,0.25,0.1,0.05)");
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// "10:100:5" -> 10, 15, ..., 100; "40:100" -> {40, 100}; "20,50,80" -> that list.
std::vector<int> parse_ladder(const std::string& text) {
  std::vector<int> parts;
  std::string item;
  const char sep = text.find(',') != std::string::npos ? ',' : ':';
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == sep) {
      char* end = nullptr;
      const long v = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0') throw UserError("'" + text + "': '" + item + "' is not a whole number");
      parts.push_back(int(v));
      item.clear();
    } else {
      item += text[i];
    }
  }
  if (sep == ':' && parts.size() == 3) {
    if (parts[2] <= 0 || parts[0] > parts[1]) throw UserError("'" + text + "': expected FIRST:LAST:STEP with FIRST <= LAST and STEP > 0");
    std::vector<int> ladder;
    for (int q = parts[0]; q <= parts[1]; q += parts[2]) ladder.push_back(q);
    if (ladder.back() != parts[1]) ladder.push_back(parts[1]);
    return ladder;
  }
  return parts;
}

// The library names an option by its field; the user typed a flag.
std::string flag_of(const std::string& field) {
  static const std::map<std::string, std::string> flags{
      {"lod.axis", "--axis"}, {"lod.sigmas", "--sigmas"}, {"lod.scales", "--scales"}, {"lod.targets", "--levels"},
      {"lod.maxError", "--max-error"}, {"fallbackLevel", "--fallback-level"}, {"tiles.grid.tileSize", "--tile-size"},
      {"tiles.grid", "--tiles"}, {"tiles.ladder", "--ladder"}, {"tiles.qualityRange", "--quality-range"}, {"tiles.quality", "--quality"},
      {"tiles.qualityStep", "--quality-step"}, {"tiles.deltaQ", "--delta-q"}, {"tiles.fallbackSize", "--fallback-size"},
      {"tiles.fallbackQuality", "--fallback-quality"}, {"tiles.mapSize", "--map-size"}, {"tiles.lambdaCount", "--lambda-count"}, {"tiles.separateFiles", "--tile-files"},
      {"input", "input"}, {"outputDir", "--output"}, {"force", "--force"}, {"read.allowMissingTexture", "--allow-missing-texture"},
      {"read.allowOutsidePaths", "--allow-outside-paths"}, {"tiles.dropAlpha", "--drop-alpha"}};
  const auto it = flags.find(field);
  return it == flags.end() ? field : it->second;
}

}  // namespace

Command add_convert_command(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* sub = app.add_subcommand("convert", "Convert a textured scan (OBJ + MTL + textures, glTF, GLB or PLY) into a glTF bundle folder");
  sub->footer("Example:\n  texmesh-gltf convert scans/statue.obj -o bundles/statue/\n\n"
              "The bundle is assembled beside the output folder and moved into place only when complete.");
  sub->add_option("input", options->input, "The .obj, .gltf, .glb or .ply file; the files it names resolve relative to it (e.g. scans/statue.obj, scans/statue.glb)")
      ->required();
  sub->add_option("-o,--output", options->outputDir, "The bundle folder to write (e.g. -o bundles/statue/)")->required();
  sub->add_flag("--glb", options->glb, "Write the core model as one .glb with embedded textures (e.g. --glb)");
  sub->add_flag("--draco", options->draco,
                "Compress the core mesh with KHR_draco_mesh_compression; lossy, and loaders then need a Draco decoder (e.g. --draco)");
  sub->add_flag("--meshopt", options->meshopt,
                "Also store the level data with EXT_meshopt_compression (order-preserving; uncompressed files stay) (e.g. --meshopt)");
  sub->add_flag("-f,--force", options->force, "Replace the output folder if it exists and is not empty (e.g. -f)");
  sub->add_flag("--allow-missing-texture", options->read.allowMissingTexture,
                "Use flat materials when an MTL library or texture is missing or unreadable (e.g. --allow-missing-texture)");
  sub->add_flag("--allow-outside-paths", options->read.allowOutsidePaths,
                "Let mtllib/map_Kd paths, glTF image uris and PLY TextureFile names point outside the scan's folder (e.g. --allow-outside-paths)");
  auto single_sided = std::make_shared<bool>(false);
  sub->add_flag("--single-sided", *single_sided,
                "Cull back faces; the default shows both sides, since scans are rarely closed (e.g. --single-sided)");

  auto analysis = std::make_shared<std::string>("surface");
  auto axis = std::make_shared<std::string>("y");
  auto levels = std::make_shared<std::string>("0.5,0.25,0.1,0.05");
  sub->add_option("--analysis", *analysis,
                  "Scale-space analysis: 'surface' (any mesh) or 'cylindrical' (turntable scans, R(alpha, y) around --axis) (e.g. --analysis cylindrical)")
      ->check(CLI::IsMember({"surface", "cylindrical"}))
      ->capture_default_str();
  sub->add_option("--axis", *axis, "Axis of a cylindrical analysis: x, y or z (e.g. --axis z)")->check(CLI::IsMember({"x", "y", "z"}))->capture_default_str();
  sub->add_option("--sigmas", options->lod.sigmas,
                  "Scale-space sigmas in model units, ascending; default: from the mean edge length (e.g. --sigmas 0.002,0.004,0.008)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  sub->add_option("--scales", options->lod.scales, "Number of derived scales, the original included (e.g. --scales 10)")
      ->check(CLI::Range(2, 40))
      ->capture_default_str();
  sub->add_option("--levels", *levels,
                  "Triangle fractions of the coarser levels, or 'none' for the original only (e.g. --levels 0.4,0.15,0.04)")
      ->capture_default_str();
  sub->add_option("--fallback-level", options->fallbackLevel,
                  "Level the core glTF shows, 0 = the coarsest (e.g. --fallback-level 1)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--max-error", options->lod.maxError,
                  "Largest geometric error a removal may cause, as a fraction of the bounding-box diagonal (e.g. --max-error 0.02)")
      ->check(CLI::Range(1e-6, 1.0))
      ->capture_default_str();

  auto tiles = std::make_shared<std::string>();
  auto ladder = std::make_shared<std::string>("10:100:5");
  auto quality_range = std::make_shared<std::string>("40:100");
  auto tile_files = std::make_shared<std::string>("both");
  auto& t = options->tiles;
  sub->add_option("--tiles", *tiles, "Texture tile grid COLUMNSxROWS, at most 16x16; default: tiles of at least 128 px (e.g. --tiles 8x8)");
  sub->add_option("--tile-size", t.grid.tileSize, "Tile side in texels, a multiple of 16 (e.g. --tile-size 256)")->check(CLI::PositiveNumber);
  sub->add_option("--ladder", *ladder, "JPEG qualities every tile is stored at: FIRST:LAST:STEP or a list (e.g. --ladder 20:100:10)")->capture_default_str();
  sub->add_option("--quality", t.quality, "Default quality Q of the finest level; coarser levels get --quality-step less each (e.g. --quality 85)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  sub->add_option("--quality-step", t.qualityStep, "How much lower each coarser level's default quality is (e.g. --quality-step 0)")
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  sub->add_option("--quality-range", *quality_range, "Bounds LOW:HIGH of every tile's quality, both on the ladder (e.g. --quality-range 30:95)")
      ->capture_default_str();
  sub->add_option("--delta-q", t.deltaQ, "dQ of the quality rule q = Q + (eta - Gamma) dQ; default HIGH - LOW (e.g. --delta-q 40)")->check(CLI::Range(0.0, 100.0));
  sub->add_option("--fallback-size", t.fallbackSize, "Longer side of the core glTF's texture in pixels (e.g. --fallback-size 512)")
      ->check(CLI::Range(16, 16384))
      ->capture_default_str();
  sub->add_option("--fallback-quality", t.fallbackQuality, "JPEG quality of the core glTF's texture (e.g. --fallback-quality 70)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  sub->add_option("--map-size", t.mapSize,
                  "Longer side of the core's other material maps (normal, occlusion, metallic-roughness, emissive) in pixels; 0 leaves them out "
                  "(e.g. --map-size 256)")
      ->capture_default_str();
  sub->add_option("--lambda-count", t.lambdaCount, "Rows of the rate-distortion grid the client chooses from, at most (e.g. --lambda-count 64)")
      ->check(CLI::Range(2, 10001))
      ->capture_default_str();
  sub->add_flag("!--texel-weights", t.surfaceWeights,
                "Weigh every reached texel's error alike in the distortion tables, not by the surface it covers (e.g. --texel-weights)");
  sub->add_flag("--progressive", t.progressive,
                "Also write the tiles as one stream of progressive JPEG scans, best gain per byte first, that a client can cut anywhere "
                "(e.g. --progressive)");
  sub->add_flag("--previews", t.previews, "Write PNG previews of feature density and tile quality per level to previews/ (e.g. --previews)");
  sub->add_flag("--drop-alpha", t.dropAlpha, "Drop a texture's alpha even where the UVs reach transparent texels (e.g. --drop-alpha)");
  sub->add_option("--tile-files", *tile_files, "Tile storage: 'both' (a file per tile and a pack per quality), 'separate' or 'packed' (e.g. --tile-files separate)")
      ->check(CLI::IsMember({"both", "separate", "packed"}))
      ->capture_default_str();

  return {sub, [options, analysis, axis, levels, single_sided, tiles, ladder, quality_range, tile_files, &global]() {
            auto& to = options->tiles;
            if (!tiles->empty()) {
              const auto x = tiles->find('x');
              try {
                if (x == std::string::npos) throw std::invalid_argument(*tiles);
                to.grid.columns = std::stoi(tiles->substr(0, x));
                to.grid.rows = std::stoi(tiles->substr(x + 1));
              } catch (const std::exception&) {
                throw UserError("--tiles '" + *tiles + "': expected COLUMNSxROWS, e.g. --tiles 16x16");
              }
              if (to.grid.columns < 1 || to.grid.rows < 1) throw UserError("--tiles '" + *tiles + "': at least 1x1");
            }
            to.ladder = parse_ladder(*ladder);
            const std::vector<int> range = parse_ladder(*quality_range);
            if (range.size() != 2) throw UserError("--quality-range '" + *quality_range + "': expected LOW:HIGH, e.g. 40:100");
            to.qualityLow = range[0];
            to.qualityHigh = range[1];
            to.separateFiles = *tile_files != "packed";
            to.packs = *tile_files != "separate";
            options->doubleSided = !*single_sided;
            options->lod.analysis = *analysis == "cylindrical" ? LodOptions::Analysis::Cylindrical : LodOptions::Analysis::Surface;
            options->lod.axis = *axis == "x" ? 0 : (*axis == "y" ? 1 : 2);
            options->lod.targets = parse_level_targets(*levels);
            restart_with_huge_pages(global.argv);  // the options are good: now the work pays for it
            TerminalProgress progress(global.quiet, global.verbose);
            keep_freed_memory_for_reuse();
            ConvertResult r;
            try {
              progress.begin("loading the converter", 0);
              const ConvertFunction convert = load_converter();
              progress.end();
              r = convert(*options, progress);
            } catch (const OptionError& e) {
              throw UserError(flag_of(e.field()) + ": " + e.problem());
            } catch (const UserError& e) {
              if (e.remedy().field.empty()) throw;
              throw UserError(e.message() + " (pass " + flag_of(e.remedy().field) + " " + e.remedy().effect + ")");
            }
            if (!global.quiet) {
              std::uint64_t total = 0;
              for (const auto& f : r.files) total += f.bytes;
              std::fprintf(stderr,
                           "texmesh-gltf: wrote %s: %zu vertices, %zu triangles in %zu level(s) (the core shows %zu), %zu material(s), "
                           "%zu texture(s), %zu file(s), %llu bytes\n",
                           r.coreFile.string().c_str(), r.vertices, r.triangles, r.levels, r.coreTriangles, r.materials, r.textures,
                           r.files.size(), static_cast<unsigned long long>(total));
            }
            return 0;
          }};
}

}  // namespace texmesh::cli
