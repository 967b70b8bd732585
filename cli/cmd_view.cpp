// texmesh-gltf view: serves a bundle and the browser runtime's viewer page on 127.0.0.1, so a bundle can
// be looked at in any browser as it streams. Static files only: any static host serves the same page.
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.h"
#include "static_server.h"
#include "terminal_progress.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

namespace fs = std::filesystem;

// The bundle's core: the file named, or the one .gltf (else .glb) in the folder named.
fs::path find_core(const fs::path& given) {
  std::error_code ec;
  if (fs::is_regular_file(given, ec)) return given;
  if (!fs::is_directory(given, ec)) throw UserError(given.string() + ": no such bundle folder or file");
  for (const char* ext : {".gltf", ".glb"}) {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(given, ec))
      if (entry.is_regular_file() && entry.path().extension() == ext) found.push_back(entry.path());
    if (found.size() == 1) return found[0];
    if (found.size() > 1) throw UserError(given.string() + ": several " + ext + " files; name the one to view");
  }
  throw UserError(given.string() + ": no .gltf or .glb in the folder");
}

void require(const fs::path& file, const std::string& remedy) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw UserError(file.string() + " is missing: " + remedy);
}

}  // namespace

Command add_view_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string bundle;
    int port = 8080;
    double limit = 10;
    std::string policy = "progressive";
    std::string portFile;
    std::string webDir = TEXMESH_WEB_DIR;
    std::string threeDir = TEXMESH_WEB_DIR "/node_modules/three";
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("view", "Serve a bundle and the streaming viewer page on 127.0.0.1 (Ctrl-C stops)");
  sub->footer("Example:\n  texmesh-gltf view bundles/statue --limit 8\n  then open the address it prints.");
  sub->add_option("bundle", o->bundle, "The bundle folder, or its .gltf/.glb (e.g. bundles/statue)")->required();
  sub->add_option("--port", o->port, "Port on 127.0.0.1; 0 picks a free one (e.g. --port 8080)")->check(CLI::Range(0, 65535));
  sub->add_option("--limit", o->limit, "The viewer's time limit in seconds, from the page's load (e.g. --limit 8)")->check(CLI::PositiveNumber);
  sub->add_option("--policy", o->policy, "The texture's scheduling: progressive (the default: the bundle's stream; without one, rd), rd, deadline, paper, smoothed, "
                  "equal or static (e.g. --policy rd)")
      ->check(CLI::IsMember({"progressive", "rd", "deadline", "paper", "smoothed", "equal", "static"}));
  sub->add_option("--port-file", o->portFile, "Write the port to this file once listening (for scripts)");
  sub->add_option("--web-dir", o->webDir, "The browser runtime's folder (its src, dist and viewer)");
  sub->add_option("--three-dir", o->threeDir, "three.js's package folder (npm ci in web/ installs it)");
  return {sub, [o, &global]() {
            const fs::path core = find_core(o->bundle);
            const fs::path web = o->webDir, three = o->threeDir;
            require(web / "dist" / "texmesh_scheduler.wasm", "build the texmesh_wasm target (scripts/install-deps.sh installs emscripten)");
            require(three / "build" / "three.module.js", "run `npm ci` in web/ (or pass --three-dir)");
            char limit[32];
            std::snprintf(limit, sizeof limit, "%g", o->limit);
            const std::string page = "/web/viewer/index.html?bundle=/bundle/" + core.filename().string() + "&limit=" + limit + "&policy=" + o->policy;
            StaticServer server({{"/bundle/", core.parent_path().empty() ? fs::path(".") : core.parent_path()}, {"/web/", web}, {"/three/", three}}, page, o->port);
            if (!o->portFile.empty()) {
              std::ofstream(o->portFile) << server.port() << "\n";
            }
            if (!global.quiet) std::fprintf(stderr, "texmesh-gltf view: http://127.0.0.1:%d/ shows %s (Ctrl-C stops)\n", server.port(), core.string().c_str());
            server.serve(cancel_requested);
            return 0;
          }};
}

}  // namespace texmesh::cli
