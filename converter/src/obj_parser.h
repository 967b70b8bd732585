// Wavefront OBJ statements, parsed into flat arrays with every index resolved and range-checked.
// Knows nothing of materials' contents, triangulation or output; see mesh_builder.h for those.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "byte_progress.h"

namespace texmesh {

inline constexpr std::uint32_t kNoIndex = 0xFFFFFFFFu;

struct ObjCorner {
  std::uint32_t position = kNoIndex;
  std::uint32_t texcoord = kNoIndex;
  std::uint32_t normal = kNoIndex;
};

struct ObjFace {
  std::uint32_t firstCorner = 0;
  std::uint32_t cornerCount = 0;
  std::uint32_t material = 0;   // index into ObjData::materialNames
  std::uint32_t smoothing = 0;  // smoothing group; 0 = off (faceted)
  std::uint64_t line = 0;
};

struct ObjLibraryRef {
  std::string name;  // as written, rest of the `mtllib` line
  std::uint64_t line = 0;
};

struct ObjData {
  std::vector<float> positions;  // xyz
  std::vector<float> colors;     // rgb per position, only when every `v` carries a colour
  std::vector<float> texcoords;  // uv, OBJ orientation (v up)
  std::vector<float> normals;    // xyz as written (not normalised)
  std::vector<ObjCorner> corners;
  std::vector<ObjFace> faces;
  std::vector<std::string> materialNames;  // in order of first `usemtl`; [0] is the implicit default
  std::vector<std::uint64_t> materialLines;
  std::vector<ObjLibraryRef> libraries;
  std::uint64_t pointElements = 0;
  std::uint64_t lineElements = 0;
  bool hasSmoothingStatements = false;
  std::vector<std::string> notices;  // statements ignored, with counts
};

struct ObjLimits {
  std::uint32_t maxPolygonCorners = 4096;  // ear clipping is quadratic in the corner count
};

// Parses UTF-8 OBJ text. `file` names the source in errors ("file:line: problem"); `progress` hears the
// bytes parsed so far once per MiB (and may throw to stop).
ObjData parse_obj(std::string_view text, const std::string& file, const ObjLimits& limits = {},
                  const ByteProgressReport& progress = {});

}  // namespace texmesh
