// Each subcommand registers its options on the app and returns the function that runs it.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace texmesh::cli {

// A registered subcommand and the function that runs it once parsed (returns the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

struct GlobalOptions {
  bool quiet = false;
  bool verbose = false;  // the time of each step when convert or stream ends
  char** argv = nullptr;  // as main had them, for a command that starts the program again
};

Command add_convert_command(CLI::App& app, const GlobalOptions& global);
Command add_inspect_command(CLI::App& app, const GlobalOptions& global);
Command add_extract_command(CLI::App& app, const GlobalOptions& global);
Command add_simulate_command(CLI::App& app, const GlobalOptions& global);
Command add_stream_command(CLI::App& app, const GlobalOptions& global);
Command add_validate_command(CLI::App& app, const GlobalOptions& global);
Command add_view_command(CLI::App& app, const GlobalOptions& global);

}  // namespace texmesh::cli
