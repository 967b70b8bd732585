// The start-up benchmark's "before": the version line from a program that links the converter and its
// image stack, as texmesh-gltf did before `convert` moved into a module.
#include <cstdio>

#include "texmesh/convert.h"
#include "texmesh/version.h"

int main(int argc, char**) {
  if (argc > 5) {  // never taken: makes the converter (and so OpenImageIO) a real dependency
    texmesh::SilentProgress quiet;
    texmesh::convert({}, quiet);
  }
  std::printf("%s\n", texmesh::generator_name().c_str());
  return 0;
}
