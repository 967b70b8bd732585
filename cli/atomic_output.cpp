#include "atomic_output.h"

#include "texmesh/durable_write.h"
#include "texmesh/gltf_file.h"
#include "texmesh/user_error.h"

namespace texmesh::cli {
namespace {

std::filesystem::path partial_of(const std::filesystem::path& target) { return target.string() + ".partial"; }

void move_into_place(const std::filesystem::path& partial, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(partial, target, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw UserError(target.string() + ": cannot write (" + ec.message() + ")");
  }
}

}  // namespace

void save_glb_atomically(const tinygltf::Model& model, const std::filesystem::path& target) {
  const auto partial = partial_of(target);
  try {
    save_gltf(model, partial, true);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw;
  }
  move_into_place(partial, target);
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  const auto partial = partial_of(target);
  try {
    write_file_durably(partial, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw;
  }
  move_into_place(partial, target);
}

}  // namespace texmesh::cli
