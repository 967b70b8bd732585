#include <cstdio>
#include <memory>

#include "atomic_output.h"
#include "commands.h"
#include "texmesh/extension.h"
#include "texmesh/gltf_file.h"
#include "texmesh/level_export.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {

Command add_extract_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string bundle, output;
    int level = -1;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("extract", "Write one level of detail of a bundle as a plain, self-contained .glb");
  sub->footer("Example:\n  texmesh-gltf extract bundles/statue/statue.gltf --level 2 -o statue-level2.glb");
  sub->add_option("bundle", options->bundle, "The bundle's .gltf or .glb (e.g. bundles/statue/statue.gltf)")->required();
  sub->add_option("--level", options->level, "Level to write, 0 = the coarsest; default the finest (e.g. --level 2)")->check(CLI::NonNegativeNumber);
  sub->add_option("-o,--output", options->output, "The .glb to write (e.g. -o statue-level2.glb)")->required();
  return {sub, [options, &global]() {
            const std::filesystem::path bundle(options->bundle);
            const tinygltf::Model model = load_gltf(bundle);
            const StreamingExtension ext = read_extension(model);
            const std::size_t level = options->level < 0 ? ext.levels.size() - 1 : std::size_t(options->level);
            if (level >= ext.levels.size())
              throw UserError("--level " + std::to_string(level) + ": the bundle has levels 0 to " + std::to_string(ext.levels.size() - 1));
            const tinygltf::Model out = standalone_level(model, bundle.parent_path(), level);
            const std::filesystem::path target(options->output);
            save_glb_atomically(out, target);
            if (!global.quiet)
              std::fprintf(stderr, "texmesh-gltf: wrote %s: level %zu, %u vertices, %u triangles\n", target.string().c_str(), level,
                           ext.levels[level].vertexCount, ext.levels[level].triangleCount);
            return 0;
          }};
}

}  // namespace texmesh::cli
