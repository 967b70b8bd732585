#include "module_loader.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <string>


namespace texmesh::cli {

void* load_module_entry(const char* module_file, const char* entry, const char* what) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path module = (ec ? std::filesystem::path(".") : exe.parent_path()) / module_file;
  // RTLD_GLOBAL is not wanted: the module's libraries stay its own. libtinygltf is already loaded (before
  // libdraco, see cmake/TexmeshTarget.cmake), so the module's tinygltf calls bind there too.
  void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw std::runtime_error(std::string("cannot load the ") + what + " module: " + dlerror());
  auto* function = reinterpret_cast<void* (*)()>(dlsym(handle, entry));
  if (!function) throw std::runtime_error(module.string() + " is not texmesh's " + what + " module");
  return function();
}

}  // namespace texmesh::cli
