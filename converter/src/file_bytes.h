// A file the converter wrote itself, read back whole (a pack, a quality's tables, an image to embed).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <vector>

#include "texmesh/user_error.h"

namespace texmesh {

// Throws UserError naming the file when it cannot be read.
inline std::vector<std::uint8_t> read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff length = in ? std::streamoff(in.tellg()) : -1;
  if (length < 0) throw UserError(path.string() + ": cannot read");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(length));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()))) throw UserError(path.string() + ": cannot read");
  return bytes;
}

}  // namespace texmesh
