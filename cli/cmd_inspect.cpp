#include <cstdio>
#include <memory>

#include "commands.h"
#include "texmesh/inspect.h"

namespace texmesh::cli {

Command add_inspect_command(CLI::App& app, const GlobalOptions&) {
  struct Options {
    std::string file;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("inspect", "Summarise a glTF/GLB: meshes, materials, textures, buffers, the streaming extension");
  sub->footer("Example:\n  texmesh-gltf inspect bundles/statue/statue.gltf --json");
  sub->add_option("file", options->file, "The .gltf or .glb to read (e.g. bundles/statue/statue.gltf)")->required();
  sub->add_flag("--json", options->json, "Print the same summary as JSON (e.g. --json)");
  return {sub, [options]() {
            const BundleSummary s = summarize_bundle(options->file);
            const std::string out = options->json ? to_json(s).dump(2) + "\n" : to_text(s);
            std::fwrite(out.data(), 1, out.size(), stdout);
            return 0;
          }};
}

}  // namespace texmesh::cli
