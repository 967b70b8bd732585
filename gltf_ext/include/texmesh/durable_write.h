// Files written so that they are complete or absent: every write checked (a full disk fails, it does not
// leave a short file behind as a success), the data synced to the disk before the file counts as written.
// Callers write to a temporary name and rename it into place.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

namespace texmesh {

// Writes `bytes` to `path` (replacing it), fsync'ed. Throws UserError "<path>: cannot write (<why>)".
void write_file_durably(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

}  // namespace texmesh
