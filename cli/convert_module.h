// `convert` is the only subcommand that needs the image stack (OpenImageIO and its ~250 shared
// libraries, 0.4 s of dynamic loading before main). It lives in a module beside the executable, loaded
// when a conversion runs, so every other subcommand starts in milliseconds.
#pragma once

#include "texmesh/convert.h"

namespace texmesh::cli {

using ConvertFunction = ConvertResult (*)(const ConvertOptions&, Progress&);

// The module's texmesh::convert; throws std::runtime_error naming the module when it cannot be loaded.
ConvertFunction load_converter();

}  // namespace texmesh::cli

// The module's one exported symbol.
extern "C" void* texmesh_convert_function();
