// Built into the texmesh-convert module only: hands the executable the converter's entry point.
#include "convert_module.h"

extern "C" __attribute__((visibility("default"))) texmesh::cli::ConvertFunction texmesh_convert_function() { return &texmesh::convert; }
