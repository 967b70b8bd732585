// libFuzzer target: the PLY parser on arbitrary bytes, then what convert does next with its faces (the
// mesh builder's triangulation and welding). Any outcome but parsed data or an InputError is a bug: a
// crash, a sanitizer report, a hang, another exception type.
#include <cstdint>
#include <span>
#include <vector>

#include "mesh_builder.h"
#include "obj_parser.h"
#include "ply_parser.h"
#include "texmesh/user_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    texmesh::PlyLimits limits;
    limits.maxFaceCorners = 64;  // keeps ear clipping's quadratic cost out of the fuzzer's timeouts
    const texmesh::PlyData ply = texmesh::parse_ply(std::span(data, size), "fuzz.ply", limits);
    texmesh::ObjData soup;
    soup.positions = ply.positions;
    soup.materialNames = {""};
    soup.materialLines = {0};
    for (std::size_t f = 0; f + 1 < ply.faceStarts.size(); ++f) {
      soup.faces.push_back({std::uint32_t(soup.corners.size()), ply.faceStarts[f + 1] - ply.faceStarts[f], 0, 1, 0});
      for (std::uint32_t c = ply.faceStarts[f]; c < ply.faceStarts[f + 1]; ++c) soup.corners.push_back({ply.corners[c], texmesh::kNoIndex, texmesh::kNoIndex});
    }
    texmesh::SilentProgress quiet;
    texmesh::MeshBuildStats stats;
    (void)texmesh::build_triangle_mesh(soup, {0}, {}, quiet, stats);
  } catch (const texmesh::InputError&) {
  }
  return 0;
}
