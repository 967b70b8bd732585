// Durations and bandwidths as users write them: "10s", "500ms", "2min"; "40KB/s", "0.5MB/s",
// "2Mbit/s", "320kbit/s" (KB = 1000 bytes, as everywhere in texmesh-gltf).
#pragma once

#include <string>

namespace texmesh::cli {

double parse_seconds(const std::string& text, const std::string& option);
double parse_bytes_per_second(const std::string& text, const std::string& option);

}  // namespace texmesh::cli
