#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "terminal_progress.h"
#include "texmesh/bundle_validation.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {

Command add_validate_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string file;
    bool deep = false, json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("validate", "Check a bundle against the TEXMESH_adaptive_streaming specification (spec/README.md, Rules)");
  sub->footer("Examples:\n  texmesh-gltf validate bundles/statue/statue.gltf\n  texmesh-gltf validate bundles/statue/statue.glb --deep --json\n\n"
              "Exit codes: 0 valid, 1 violations found (one line each: rule, JSON pointer, reason), 2 the file cannot be read.");
  sub->add_option("file", o->file, "The bundle's .gltf or .glb (e.g. bundles/statue/statue.gltf)")->required();
  sub->add_flag("--deep", o->deep, "Also decode every tile at every quality (rule 12; e.g. --deep)");
  sub->add_flag("--json", o->json, "Print the result as JSON (e.g. --json)");
  return {sub, [o, &global]() {
            const ValidationResult r = validate_bundle(o->file, {o->deep, [](std::size_t) {
              if (cancel_requested()) throw Cancelled();  // Ctrl-C during a long --deep check
            }});
            if (o->json) {
              nlohmann::json j{{"file", o->file}, {"valid", r.violations.empty()}, {"deep", o->deep}, {"filesChecked", r.filesChecked},
                               {"tilesDecoded", r.tilesDecoded}, {"violations", nlohmann::json::array()}};
              for (const Violation& v : r.violations) j["violations"].push_back({{"rule", v.rule}, {"pointer", v.pointer}, {"message", v.message}});
              std::printf("%s\n", j.dump(2).c_str());
            } else {
              for (const Violation& v : r.violations) std::printf("%s: rule %d: %s: %s\n", o->file.c_str(), v.rule, v.pointer.empty() ? "(document)" : v.pointer.c_str(), v.message.c_str());
              if (r.violations.empty() && !global.quiet)
                std::printf("%s: valid (%zu files checked%s)\n", o->file.c_str(), r.filesChecked,
                            o->deep ? (", " + std::to_string(r.tilesDecoded) + " tiles decoded").c_str() : "");
            }
            return r.violations.empty() ? 0 : 1;
          }};
}

}  // namespace texmesh::cli
