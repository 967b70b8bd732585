// The CLI's modules: shared objects beside the executable that hold what few subcommands need, so that
// the libraries they pull in are loaded only when one of those runs (cli/convert_module.h,
// cli/http_module.h).
#pragma once

namespace texmesh::cli {

// Loads `module_file` from the executable's folder and returns what its extern "C" `entry` returns (the
// module's function). Throws std::runtime_error naming `what` when the module cannot be loaded or is not
// one of ours.
void* load_module_entry(const char* module_file, const char* entry, const char* what);

}  // namespace texmesh::cli
