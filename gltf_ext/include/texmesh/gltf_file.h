// Reading and writing .gltf/.glb files through tinygltf, with errors as UserError and no image decoding
// (texmesh never needs decoded pixels from a glTF it reads back; it reads image bytes itself).
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace texmesh {

// Loads a .gltf (with its external buffers) or .glb, chosen by content, within the readers' bounds
// (texmesh/reader_limits.h). Throws UserError.
tinygltf::Model load_gltf(const std::filesystem::path& path);

// The same from bytes already in memory: external resources resolve against `base_dir` through `fs`
// (tinygltf's file system callbacks; nullptr = the files of `base_dir`, confined to it: links resolved,
// regular files only, each buffer's file of the size it declares).
tinygltf::Model load_gltf_bytes(std::vector<std::uint8_t> bytes, const std::string& base_dir, const tinygltf::FsCallbacks* fs,
                                const std::string& name);

// Writes `model`; buffers with a uri are written beside it, images are referenced, not written.
void save_gltf(const tinygltf::Model& model, const std::filesystem::path& path, bool glb);

}  // namespace texmesh
