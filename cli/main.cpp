// texmesh-gltf: a thin shell over the libraries. Exit codes: 0 success, 1 a check found problems
// (validate), 2 bad input or usage, 3 internal error, 130 interrupted.
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "terminal_progress.h"
#include "texmesh/version.h"
#include "texmesh/user_error.h"

int main(int argc, char** argv) {
  using namespace texmesh::cli;
  install_cancel_handlers();
  CLI::App app{"texmesh-gltf: textured 3D scans to glTF 2.0 bundles that stream adaptively.", "texmesh-gltf"};
  app.set_version_flag("--version", texmesh::generator_name());
  app.require_subcommand(1);
  app.footer("Examples:\n  texmesh-gltf convert scan.obj -o out/\n  texmesh-gltf inspect out/scan.gltf --json\n\n"
             "Exit codes: 0 success, 1 check failed, 2 bad input or usage, 3 internal error, 130 interrupted.");
  GlobalOptions global;
  global.argv = argv;
  app.add_flag("-q,--quiet", global.quiet, "No progress line and no notices, only errors (e.g. texmesh-gltf -q convert scan.obj -o out)");
  app.add_flag("-v,--verbose", global.verbose, "When convert or stream ends, the wall time of each of its steps on stderr (e.g. texmesh-gltf -v convert scan.obj)");

  const Command commands[] = {add_convert_command(app, global), add_inspect_command(app, global), add_extract_command(app, global), add_simulate_command(app, global),
                              add_stream_command(app, global), add_validate_command(app, global), add_view_command(app, global)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "texmesh-gltf: error: %s (see texmesh-gltf --help)\n", e.what());
    return 2;
  }

  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
    return 2;
  } catch (const texmesh::Cancelled&) {
    std::fprintf(stderr, "texmesh-gltf: interrupted; the output was left as it was\n");
    return 130;
  } catch (const texmesh::UserError& e) {
    std::fprintf(stderr, "texmesh-gltf: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the system refuses (a name too long, a loop of links, no permission) is the user's input or
    // machine, not a bug: one line naming it.
    std::fprintf(stderr, "texmesh-gltf: error: %s: %s\n", e.path1().string().c_str(), e.code().message().c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "texmesh-gltf: error: out of memory\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "texmesh-gltf: internal error: %s\n", e.what());
    return 3;
  }
}
