// `stream` from a URL is the only use of libcurl, whose ~40 shared libraries (TLS, Kerberos, LDAP, ...)
// were most of every subcommand's start-up (docs/benchmarks.md, Start-up). The HTTP transport lives in a
// module beside the executable, loaded when a URL is streamed.
#pragma once

#include <memory>
#include <string>

#include "texmesh/transport.h"

namespace texmesh::cli {

using HttpTransportFunction = std::unique_ptr<Transport> (*)(const std::string&, const HttpOptions&);

// The module's texmesh::make_http_transport; throws std::runtime_error naming the module when it cannot
// be loaded.
HttpTransportFunction load_http_transport();

}  // namespace texmesh::cli

// The module's one exported symbol.
extern "C" void* texmesh_http_transport_function();
