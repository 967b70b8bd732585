#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#include "convert_module.h"

namespace texmesh::cli {

ConvertFunction load_converter() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path module = (ec ? std::filesystem::path(".") : exe.parent_path()) / TEXMESH_CONVERT_MODULE;
  // RTLD_GLOBAL is not wanted: the module's libraries stay its own. libtinygltf is already loaded (before
  // libdraco, see cmake/TexmeshTarget.cmake), so the module's tinygltf calls bind there too.
  void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error("cannot load the converter module: " + std::string(dlerror()));
  auto* entry = reinterpret_cast<ConvertFunction (*)()>(dlsym(handle, "texmesh_convert_function"));
  if (!entry) throw std::runtime_error(module.string() + " is not texmesh's converter module");
  return entry();
}

}  // namespace texmesh::cli
