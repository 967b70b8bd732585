// Built into the texmesh-convert module only: hands the executable the converter's entry point.
#include "convert_module.h"

extern "C" __attribute__((visibility("default"))) void* texmesh_convert_function() {
  return reinterpret_cast<void*>(static_cast<texmesh::cli::ConvertFunction>(&texmesh::convert));
}
