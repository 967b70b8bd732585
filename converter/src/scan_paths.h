// Names and paths every scan reader resolves the same way: the bundle name from the input's stem, and
// the files a scan names (material libraries, textures, images), confined to the scan's folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace texmesh {

// `text` with every character but letters, digits, '-' and '_' replaced by '_'; `otherwise` when empty.
std::string file_safe_name(const std::string& text, const std::string& otherwise);

// Both canonical: `path` is `root` or below it.
bool is_inside(const std::filesystem::path& path, const std::filesystem::path& root);

// `name` as written in `referrer` (at `line`), resolved against `base` and made canonical; an InputError
// when it leaves `root` (the scan's canonical folder) and `allow_outside` is false. `what` names the
// reference in the message ("texture", "material library").
std::filesystem::path resolve_scan_reference(const std::string& name, const std::filesystem::path& base, const std::filesystem::path& root,
                                             bool allow_outside, const std::string& referrer, std::uint64_t line, const char* what);

}  // namespace texmesh
