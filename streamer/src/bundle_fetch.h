// The mesh phase's reading: the core file's JSON through a transport, parsed by tinygltf with every
// external buffer stood in by zeros; the session then fills in exactly the buffers (or, for the tables,
// the byte ranges) that the level it reaches needs, so nothing a level does not use crosses the network.
#pragma once

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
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

// Reads the fetched .gltf or .glb `file` (`name` for messages). Throws UserError when it is not glTF or
// lacks the extension.
CoreDocument read_core(std::vector<std::uint8_t> file, const std::string& name);

// External buffers that a model of `level` reads: the vertex blocks of it and of every coarser level and
// its indices (the core mesh's own buffer, index 0, stands apart: it comes with the core). With
// `compressed`, the EXT_meshopt_compression copies where the bundle has them (for a client that decodes them).
std::vector<int> level_buffers(const CoreDocument& core, std::size_t level, bool compressed = false);

// One step of mesh refinement, the rule the CLI and the browser runtime share: the finest level in
// (current, wanted] whose buffers not yet `held` would cross the link (`seconds_for(bytes, requests)`) within
// `seconds`. `estimate` is that step's, or the coarsest candidate's when none fits (level then empty).
struct MeshStep {
  std::optional<std::size_t> level;
  std::vector<int> buffers;  // what the step needs, held ones included
  double estimate = 0;       // seconds
};
MeshStep next_mesh_step(const CoreDocument& core, std::size_t current, std::size_t wanted, const std::set<int>& held,
                        const std::function<double(double bytes, std::size_t requests)>& seconds_for, double seconds,
                        bool compressed = false);

// Byte ranges of the tables buffer that a client of `level` reads: the size and used-tile tables of
// every texture, and either that level's feature counts and Gamma tables or (`rate_distortion`, when
// every texture has them) the rate-distortion tables; with `progressive`, when every texture has the
// stream, only what its reader uses (the used tiles, the fallback's distortions and the stream's
// tables); neighbours closer than a few KB merged.
std::vector<ByteRange> table_ranges(const CoreDocument& core, std::size_t level, bool rate_distortion, bool progressive = false);

// Parses the core with `fetched` (uri -> bytes) for the buffers and images already fetched; every other
// external buffer reads as zeros of its declared length until the session fills it in.
tinygltf::Model parse_core(const CoreDocument& core, const std::map<std::string, std::vector<std::uint8_t>>& fetched);

}  // namespace texmesh
