// Output files appear whole or not at all: each is written beside its target and renamed into place.
#pragma once

#include <tiny_gltf.h>

#include <filesystem>
#include <string>

namespace texmesh::cli {

void save_glb_atomically(const tinygltf::Model& model, const std::filesystem::path& target);
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

}  // namespace texmesh::cli
