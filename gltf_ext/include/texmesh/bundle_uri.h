// The URIs of a bundle (buffers, images, expanded tile templates) are relative references that stay inside
// the bundle's folder (spec/README.md, rule 11). One check for every reader: validate, the streaming
// client's local transports.
#pragma once

#include <string>

namespace texmesh {

// The URI with %XX escapes decoded: the file path it names relative to the bundle.
std::string uri_path(const std::string& uri);

// Empty when `uri` is relative and stays inside the bundle's folder, else why not (e.g. "'../x' leaves
// the bundle's folder"). data: URIs are not paths; callers treat them apart.
std::string relative_uri_problem(const std::string& uri);

}  // namespace texmesh
