// Built into the texmesh-http module only: hands the executable the HTTP transport's factory.
#include "http_module.h"

extern "C" __attribute__((visibility("default"))) void* texmesh_http_transport_function() {
  return reinterpret_cast<void*>(static_cast<texmesh::cli::HttpTransportFunction>(&texmesh::make_http_transport));
}
