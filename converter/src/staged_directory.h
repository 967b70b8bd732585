// An output directory that appears all at once: the bundle is assembled in a hidden sibling folder and
// swapped into place only when complete, so a failed or killed run leaves the target as it was.
#pragma once

#include <filesystem>

namespace texmesh {

class StagedDirectory {
 public:
  // Throws UserError when `target` exists, is not empty and `replace` is false, or is not a directory.
  StagedDirectory(std::filesystem::path target, bool replace);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }
  // Atomically puts the staged folder at the target (exchanging with an existing one), then removes the old.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Removes staging folders of earlier runs that were killed (their process no longer exists).
void remove_stale_staging(const std::filesystem::path& target);

}  // namespace texmesh
