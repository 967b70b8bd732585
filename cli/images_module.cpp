// Built into the texmesh-images module only: hands the converter module OpenImageIO's readers.
#include "images_module.h"

extern "C" __attribute__((visibility("default"))) void* texmesh_other_image_functions() {
  static texmesh::cli::OtherImageFunctions functions{&texmesh::probe_other_image, &texmesh::load_other_image};
  return &functions;
}
