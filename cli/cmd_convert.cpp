#include <cstdio>
#include <memory>

#include "commands.h"
#include "terminal_progress.h"
#include "texmesh/convert.h"

namespace texmesh::cli {

Command add_convert_command(CLI::App& app, const GlobalOptions& global) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* sub = app.add_subcommand("convert", "Convert a textured OBJ scan (OBJ + MTL + textures) into a glTF bundle folder");
  sub->footer("Example:\n  texmesh-gltf convert scans/statue.obj -o bundles/statue/\n\n"
              "The bundle is assembled beside the output folder and moved into place only when complete.");
  sub->add_option("input", options->input, "The .obj file; MTL libraries and textures resolve relative to it (e.g. scans/statue.obj)")
      ->required();
  sub->add_option("-o,--output", options->outputDir, "The bundle folder to write (e.g. -o bundles/statue/)")->required();
  sub->add_flag("--glb", options->glb, "Write the core model as one .glb with embedded textures (e.g. --glb)");
  sub->add_flag("-f,--force", options->force, "Replace the output folder if it exists and is not empty (e.g. -f)");
  sub->add_flag("--allow-missing-texture", options->read.allowMissingTexture,
                "Use flat materials when an MTL library or texture is missing or unreadable (e.g. --allow-missing-texture)");
  sub->add_flag("--allow-outside-paths", options->read.allowOutsidePaths,
                "Let mtllib/map_Kd paths point outside the OBJ's folder (e.g. --allow-outside-paths)");
  sub->add_flag("!--single-sided", options->doubleSided,
                "Cull back faces; the default shows both sides, since scans are rarely closed (e.g. --single-sided)");

  return {sub, [options, &global]() {
            TerminalProgress progress(global.quiet);
            const ConvertResult r = convert(*options, progress);
            if (!global.quiet) {
              std::uint64_t total = 0;
              for (const auto& f : r.files) total += f.bytes;
              std::fprintf(stderr, "texmesh-gltf: wrote %s: %zu vertices, %zu triangles, %zu material(s), %zu texture(s), %zu file(s), %llu bytes\n",
                           r.coreFile.string().c_str(), r.vertices, r.triangles, r.materials, r.textures, r.files.size(),
                           static_cast<unsigned long long>(total));
            }
            return 0;
          }};
}

}  // namespace texmesh::cli
