#include "staged_directory.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "texmesh/user_error.h"

namespace texmesh {
namespace fs = std::filesystem;
namespace {

const char* kStagingMark = ".texmesh-staging-";

fs::path staging_path(const fs::path& target, long pid) {
  return target.parent_path() / ("." + target.filename().string() + kStagingMark + std::to_string(pid));
}

fs::path normalized_target(fs::path target) {
  target = fs::absolute(target).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/" names the folder "out"
  return target;
}

}  // namespace

void remove_stale_staging(const fs::path& raw_target) {
  const fs::path target = normalized_target(raw_target);
  const std::string prefix = "." + target.filename().string() + kStagingMark;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)) continue;  // still running
    fs::remove_all(entry.path(), ec);
  }
}

StagedDirectory::StagedDirectory(fs::path target, bool replace) : target_(normalized_target(std::move(target))) {
  std::error_code ec;
  const auto status = fs::status(target_, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw UserError(target_.string() + ": exists and is not a directory");
    if (!replace && !fs::is_empty(target_, ec))
      throw UserError(target_.string() + ": exists and is not empty", Remedy{"force", "to replace it"});
  }
  const fs::path parent = target_.parent_path();
  if (!fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) throw UserError(parent.string() + ": cannot create the output's parent folder: " + ec.message());
  }
  remove_stale_staging(target_);
  staging_ = staging_path(target_, static_cast<long>(getpid()));
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw UserError(staging_.string() + ": cannot create the staging folder: " + ec.message());
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    // renameat2(RENAME_EXCHANGE) swaps the two folders in one step: no moment without a complete target.
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
      throw UserError(target_.string() + ": cannot replace: " + std::strerror(errno));
    committed_ = true;
    fs::remove_all(staging_, ec);  // now holds the previous bundle
    return;
  }
  if (std::rename(staging_.c_str(), target_.c_str()) != 0)
    throw UserError(target_.string() + ": cannot move the bundle into place: " + std::strerror(errno));
  committed_ = true;
}

}  // namespace texmesh
