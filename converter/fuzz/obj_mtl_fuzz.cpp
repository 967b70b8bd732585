// libFuzzer target: the OBJ and MTL parsers on arbitrary text (decoded as convert decodes a file first).
// Any outcome but parsed data or an InputError is a bug: a crash, a sanitizer report, a hang, another
// exception type.
#include <cstdint>
#include <string>
#include <vector>

#include "mesh_builder.h"
#include "mtl_parser.h"
#include "obj_parser.h"
#include "text_decoding.h"
#include "texmesh/user_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text;
  try {
    text = texmesh::decode_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz").text;
  } catch (const texmesh::InputError&) {
    return 0;
  }
  try {
    texmesh::ObjLimits limits;
    limits.maxPolygonCorners = 64;  // keeps ear clipping's quadratic cost out of the fuzzer's timeouts
    const texmesh::ObjData obj = texmesh::parse_obj(text, "fuzz.obj", limits);
    // Then what convert does next with it: triangulation and the vertex welding of the mesh builder.
    texmesh::SilentProgress quiet;
    texmesh::MeshBuildStats stats;
    (void)texmesh::build_triangle_mesh(obj, std::vector<std::uint32_t>(obj.materialNames.size(), 0), {}, quiet, stats);
  } catch (const texmesh::InputError&) {
  }
  try {
    (void)texmesh::parse_mtl(text, "fuzz.mtl");
  } catch (const texmesh::InputError&) {
  }
  return 0;
}
