// Stanford PLY, ASCII and binary (either byte order), parsed into the arrays a textured scan needs, as
// photogrammetry tools (Meshroom, OpenMVS, COLMAP) and MeshLab write them: vertex x y z, optional
// normals (nx ny nz), colours (red green blue, integer or float), per-vertex UVs (u v, s t, texture_u
// texture_v, texture_s texture_t), faces as vertex_indices/vertex_index lists with optional per-face
// `texcoord` lists and `texnumber`, and the textures named by `comment TextureFile` lines. Other
// elements and properties are read past. Knows nothing of triangulation or materials.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "byte_progress.h"

namespace texmesh {

struct PlyData {
  std::vector<float> positions;  // xyz per vertex
  std::vector<float> normals;    // xyz per vertex, empty when the file has none
  std::vector<float> colors;     // rgb in [0, 1] per vertex, empty when the file has none
  std::vector<float> texcoords;  // uv per vertex, OBJ orientation (v up), empty when the file has none
  std::vector<std::uint32_t> faceStarts;  // per face, its first corner; one more entry closes the last face
  std::vector<std::uint32_t> corners;     // vertex index per face corner
  std::vector<float> cornerTexcoords;     // uv per face corner (`texcoord` lists), empty when the faces have none
  std::vector<std::int32_t> faceTexture;  // per face, `texnumber`; empty when the faces have none
  std::vector<std::string> textureFiles;  // `comment TextureFile` names, in order
  std::uint64_t facesDropped = 0;         // faces with fewer than 3 corners
  std::uint64_t otherElements = 0;        // elements read past (edges, materials, ...)
};

struct PlyLimits {
  std::uint32_t maxFaceCorners = 4096;  // as the OBJ reader: ear clipping is quadratic in the corner count
};

// Parses a whole PLY file. `file` names it in errors (InputError "file:line: problem"; the line is the
// ASCII line, 0 for the header's own errors in binary files and for binary data). `progress` hears the
// bytes read once per MiB (and may throw to stop).
PlyData parse_ply(std::span<const std::uint8_t> bytes, const std::string& file, const PlyLimits& limits = {},
                  const ByteProgressReport& progress = {});

}  // namespace texmesh
