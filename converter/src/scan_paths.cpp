#include "scan_paths.h"

#include <cctype>

#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;

std::string file_safe_name(const std::string& text, const std::string& otherwise) {
  std::string out;
  for (char c : text) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out.empty() ? otherwise : out;
}

bool is_inside(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p)
    if (p == path.end() || *p != *r) return false;
  return true;
}

fs::path resolve_scan_reference(const std::string& name, const fs::path& base, const fs::path& root, bool allow_outside,
                                const std::string& referrer, std::uint64_t line, const char* what) {
  fs::path p(name);
  if (p.is_relative()) p = base / p;
  p = fs::weakly_canonical(p);
  if (!allow_outside && !is_inside(p, root))
    throw InputError(referrer, line, std::string(what) + " '" + name + "' is outside the input's folder " + root.string(),
                     Remedy{"read.allowOutsidePaths", "to allow it"});
  return p;
}

}  // namespace texmesh
