// The executable's two modules (the module files' names come from the build).
#include "convert_module.h"
#include "http_module.h"
#include "module_loader.h"

namespace texmesh::cli {

ConvertFunction load_converter() {
  return reinterpret_cast<ConvertFunction>(load_module_entry(TEXMESH_CONVERT_MODULE, "texmesh_convert_function", "converter"));
}

HttpTransportFunction load_http_transport() {
  return reinterpret_cast<HttpTransportFunction>(load_module_entry(TEXMESH_HTTP_MODULE, "texmesh_http_transport_function", "HTTP"));
}

}  // namespace texmesh::cli
