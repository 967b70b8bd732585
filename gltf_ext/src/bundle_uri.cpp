#include "texmesh/bundle_uri.h"

#include <algorithm>
#include <cctype>

#include <sys/stat.h>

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

std::string confined_file_problem(const std::filesystem::path& folder, const std::filesystem::path& file) { return ConfinedFolder(folder).problem(file); }

std::string ConfinedFolder::problem(const std::filesystem::path& file, std::uint64_t* size) {
  namespace fs = std::filesystem;
  // The common case first, without resolving the folder's own path for every file of a bundle: `file` is
  // spelled below the folder and no component below it is a link, so it cannot leave.
  const fs::path below = file.lexically_relative(folder_);
  bool plain = !below.empty();
  for (const fs::path& part : below) plain = plain && part != ".." && part != "." && !part.empty();
  if (plain) {
    fs::path at = folder_;
    for (auto part = below.begin(); part != below.end(); ++part) {
      at /= *part;
      const bool leaf = std::next(part) == below.end();
      if (!leaf && plain_directories_.contains(at.native())) continue;
      struct ::stat st {};
      if (::lstat(at.c_str(), &st) != 0) return "not found";
      if (S_ISLNK(st.st_mode)) break;  // a link below the folder: resolve it the full way below
      if (leaf) {
        if (!S_ISREG(st.st_mode)) return "is not a regular file";
        if (size) *size = std::uint64_t(st.st_size);
        return {};
      }
      if (!S_ISDIR(st.st_mode)) return "not found";  // a file is not a folder
      plain_directories_.insert(at.native());
    }
  }
  std::error_code ec;
  const fs::path real = fs::canonical(file, ec);
  if (ec) return "not found";
  const fs::path root = fs::canonical(folder_, ec);
  if (ec) return "the bundle's folder is not found";
  if (std::mismatch(root.begin(), root.end(), real.begin(), real.end()).first != root.end()) return "resolves to " + real.string() + ", outside the bundle's folder";
  struct ::stat st {};
  if (::stat(real.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "is not a regular file";
  if (size) *size = std::uint64_t(st.st_size);
  return {};
}

}  // namespace texmesh
