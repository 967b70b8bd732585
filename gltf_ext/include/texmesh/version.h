// The tool's name and version, written as every glTF asset's generator and printed by the command line.
#pragma once

#include <string>

namespace texmesh {

// "texmesh-gltf X.Y.Z", the project's version as CMake sets it.
std::string generator_name();

}  // namespace texmesh
