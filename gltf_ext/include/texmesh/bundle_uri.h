// The URIs of a bundle (buffers, images, expanded tile templates) are relative references that stay inside
// the bundle's folder (spec/README.md, rule 11). One check for every reader: validate, inspect, extract,
// the streaming client's transports.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <unordered_set>

namespace texmesh {

// The URI with %XX escapes decoded: the file path it names relative to the bundle.
std::string uri_path(const std::string& uri);

// Empty when `uri` is relative and stays inside the bundle's folder, else why not (e.g. "'../x' leaves
// the bundle's folder"). data: URIs are not paths; callers treat them apart.
std::string relative_uri_problem(const std::string& uri);

// Empty when `file` (a path inside `folder` by its spelling) is, with every symbolic link resolved, a
// regular file inside `folder`; else why not ("not found", "resolves to ..., outside the bundle's folder"
// through '..' or a link, "is not a regular file": a FIFO or a device would hang or never end a read).
std::string confined_file_problem(const std::filesystem::path& folder, const std::filesystem::path& file);

// The same check for the many files of one bundle (thousands of tiles in a few folders): each real
// directory below the folder is looked at once, and a plain file costs one lstat, which also gives its
// size. For one reader at a time; it trusts that a directory it has seen is not replaced meanwhile.
class ConfinedFolder {
 public:
  explicit ConfinedFolder(std::filesystem::path folder) : folder_(std::move(folder)) {}
  // As confined_file_problem; when empty and `size` is given, the file's size in bytes.
  std::string problem(const std::filesystem::path& file, std::uint64_t* size = nullptr);
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
  std::unordered_set<std::string> plain_directories_;  // below folder_, neither links nor reached through one
};

}  // namespace texmesh
