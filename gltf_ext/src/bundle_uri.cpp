#include "texmesh/bundle_uri.h"

#include <algorithm>
#include <cctype>

namespace texmesh {

std::string uri_path(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) && std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

std::string relative_uri_problem(const std::string& uri) {
  if (uri.empty()) return "is empty";
  const std::string path = uri_path(uri);
  const auto colon = path.find(':'), slash = path.find('/');
  if (colon != std::string::npos && (slash == std::string::npos || colon < slash)) return "'" + uri + "' is not relative (it has a scheme)";
  if (path.front() == '/' || path.front() == '\\') return "'" + uri + "' is absolute";
  if (path.find('\\') != std::string::npos) return "'" + uri + "' contains a backslash";
  if (path.find('\0') != std::string::npos) return "'" + uri + "' contains a NUL";
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    if (path.compare(start, end - start, "..") == 0) return "'" + uri + "' leaves the bundle's folder";
    start = end + 1;
  }
  return {};
}

std::string confined_file_problem(const std::filesystem::path& folder, const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The common case first, without resolving the folder's own path for every file of a bundle: `file` is
  // spelled below `folder` and no component below it is a link, so it cannot leave.
  const fs::path below = file.lexically_relative(folder);
  bool plain = !below.empty();
  for (const fs::path& part : below) plain = plain && part != ".." && part != "." && !part.empty();
  if (plain) {
    fs::path at = folder;
    for (const fs::path& part : below) {
      at /= part;
      const fs::file_status st = fs::symlink_status(at, ec);
      if (ec || !fs::exists(st)) return "not found";
      if (fs::is_symlink(st)) break;  // a link below the folder: resolve it the full way below
      if (at == file) return fs::is_regular_file(st) ? std::string() : "is not a regular file";
    }
  }
  const fs::path real = fs::canonical(file, ec);
  if (ec) return "not found";
  const fs::path root = fs::canonical(folder, ec);
  if (ec) return "the bundle's folder is not found";
  if (std::mismatch(root.begin(), root.end(), real.begin(), real.end()).first != root.end()) return "resolves to " + real.string() + ", outside the bundle's folder";
  if (!fs::is_regular_file(real, ec)) return "is not a regular file";
  return {};
}

}  // namespace texmesh
