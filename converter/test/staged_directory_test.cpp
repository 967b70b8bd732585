#include "staged_directory.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "test_files.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(StagedDirectory, NewTargetAppearsOnlyOnCommit) {
  TempDir dir;
  const fs::path target = dir.path() / "out";
  {
    StagedDirectory staged(target, false);
    std::ofstream(staged.path() / "a.gltf") << "new";
    EXPECT_FALSE(fs::exists(target));
    staged.commit();
  }
  EXPECT_EQ(read_text(target / "a.gltf"), "new");
  EXPECT_EQ(entries(dir.path()), 1u) << "no staging folder is left behind";
}

TEST(StagedDirectory, FailureLeavesTheTargetAsItWas) {
  TempDir dir;
  const fs::path target = dir.path() / "out";
  fs::create_directory(target);
  std::ofstream(target / "old.gltf") << "old";
  {
    StagedDirectory staged(target, true);
    std::ofstream(staged.path() / "new.gltf") << "new";
    // destroyed without commit: as if the conversion threw
  }
  EXPECT_EQ(read_text(target / "old.gltf"), "old");
  EXPECT_FALSE(fs::exists(target / "new.gltf"));
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(StagedDirectory, ReplaceSwapsWholeFolders) {
  TempDir dir;
  const fs::path target = dir.path() / "out";
  fs::create_directory(target);
  std::ofstream(target / "old.gltf") << "old";
  StagedDirectory staged(target, true);
  std::ofstream(staged.path() / "new.gltf") << "new";
  staged.commit();
  EXPECT_FALSE(fs::exists(target / "old.gltf"));
  EXPECT_EQ(read_text(target / "new.gltf"), "new");
  EXPECT_EQ(entries(dir.path()), 1u);
}

TEST(StagedDirectory, RefusesANonEmptyTargetWithoutForce) {
  TempDir dir;
  fs::create_directory(dir.path() / "out");
  std::ofstream(dir.path() / "out" / "keep.txt") << "mine";
  try {
    StagedDirectory staged(dir.path() / "out/", false);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), (dir.path() / "out").string() + ": exists and is not empty (set force to replace it)");
  }
  EXPECT_EQ(read_text(dir.path() / "out" / "keep.txt"), "mine");
  std::ofstream(dir.path() / "file") << "x";
  EXPECT_THROW(StagedDirectory(dir.path() / "file", true), UserError);
  StagedDirectory empty_ok(dir.path() / "empty", false);  // a missing or empty target is fine
}

TEST(StagedDirectory, StaleStagingOfAKilledRunIsRemoved) {
  TempDir dir;
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // a pid that no longer runs
  const fs::path stale = dir.path() / (".out.texmesh-staging-" + std::to_string(child));
  fs::create_directory(stale);
  const fs::path live = dir.path() / (".out.texmesh-staging-" + std::to_string(getppid()));
  fs::create_directory(live);
  remove_stale_staging(dir.path() / "out");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live)) << "a staging folder of a running process is left alone";
}

}  // namespace
}  // namespace texmesh
