#include "texmesh/version.h"

namespace texmesh {

std::string generator_name() { return std::string("texmesh-gltf ") + TEXMESH_VERSION; }

}  // namespace texmesh
