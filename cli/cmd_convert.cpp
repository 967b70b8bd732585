#include <cstdio>
#include <cstdlib>
#include <memory>

#include "commands.h"
#include "terminal_progress.h"
#include "texmesh/convert.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

// "0.5,0.25" -> {0.5, 0.25}; "none" -> {}. Each in (0, 1), strictly descending.
std::vector<double> parse_level_targets(const std::string& text) {
  if (text == "none") return {};
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v > 0 && v < 1))
      throw UserError("--levels: '" + item + "' is not a fraction between 0 and 1 (e.g. --levels 0.5,0.25,0.1,0.05)");
    if (!out.empty() && v >= out.back()) throw UserError("--levels: fractions must be descending, got " + text);
    out.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

Command add_convert_command(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* sub = app.add_subcommand("convert", "Convert a textured OBJ scan (OBJ + MTL + textures) into a glTF bundle folder");
  sub->footer("Example:\n  texmesh-gltf convert scans/statue.obj -o bundles/statue/\n\n"
              "The bundle is assembled beside the output folder and moved into place only when complete.");
  sub->add_option("input", options->input, "The .obj file; MTL libraries and textures resolve relative to it (e.g. scans/statue.obj)")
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
                "Let mtllib/map_Kd paths point outside the OBJ's folder (e.g. --allow-outside-paths)");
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

  return {sub, [options, analysis, axis, levels, single_sided, &global]() {
            options->doubleSided = !*single_sided;
            options->lod.analysis = *analysis == "cylindrical" ? LodOptions::Analysis::Cylindrical : LodOptions::Analysis::Surface;
            options->lod.axis = *axis == "x" ? 0 : (*axis == "y" ? 1 : 2);
            options->lod.targets = parse_level_targets(*levels);
            TerminalProgress progress(global.quiet);
            const ConvertResult r = convert(*options, progress);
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
