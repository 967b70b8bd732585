// The mesh phase's reading: the core file's JSON through a transport, then exactly the buffers and
// images the chosen level needs, parsed by tinygltf with every other buffer stood in by zeros (they are
// never read), so nothing a level does not use crosses the network.
#pragma once

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "texmesh/extension.h"
#include "texmesh/transport.h"

namespace texmesh {

struct CoreDocument {
  std::vector<std::uint8_t> file;  // the .gltf or .glb as fetched
  bool glb = false;
  nlohmann::json doc;              // its JSON (the GLB's first chunk)
  StreamingExtension ext;
  std::vector<std::string> bufferUris;      // "" for a GLB's binary chunk
  std::vector<std::uint64_t> bufferLengths;
  std::vector<double> positionMin, positionMax;  // of the core mesh, for the default viewing distance
};

// Throws UserError when the file cannot be fetched, is not glTF, or lacks the extension.
CoreDocument fetch_core(Transport& transport, const std::string& core);

// Buffers the level needs: the blocks of it and of every coarser level, its indices, the tables; and
// the core mesh's own buffer (small, and it describes the fallback).
std::vector<int> buffers_for_level(const CoreDocument& core, std::size_t level);

// Parses the core with `fetched` (uri -> bytes) for the buffers and images that were fetched; any
// other external buffer reads as zeros of its declared length.
tinygltf::Model parse_core(const CoreDocument& core, const std::map<std::string, std::vector<std::uint8_t>>& fetched);

}  // namespace texmesh
