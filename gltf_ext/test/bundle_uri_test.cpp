#include "texmesh/bundle_uri.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace texmesh {
namespace {

TEST(BundleUri, AcceptsRelativePathsInsideTheBundle) {
  for (const char* uri : {"a.bin", "tiles/0/q050/3_4.jpg", "my%20scan.bin", "dir/..hidden", "x..y/z"}) EXPECT_EQ(relative_uri_problem(uri), "") << uri;
}

TEST(BundleUri, RefusesWhatLeavesOrIsNotAPath) {
  EXPECT_NE(relative_uri_problem("../a.bin").find("leaves"), std::string::npos);
  EXPECT_NE(relative_uri_problem("a/../../b").find("leaves"), std::string::npos);
  EXPECT_NE(relative_uri_problem("a/..").find("leaves"), std::string::npos);
  EXPECT_NE(relative_uri_problem("%2e%2E/a.bin").find("leaves"), std::string::npos);
  EXPECT_NE(relative_uri_problem("/etc/passwd").find("absolute"), std::string::npos);
  EXPECT_NE(relative_uri_problem("%2Fetc/passwd").find("absolute"), std::string::npos);
  EXPECT_NE(relative_uri_problem("https://host/a").find("scheme"), std::string::npos);
  EXPECT_NE(relative_uri_problem("C:/a").find("scheme"), std::string::npos);
  EXPECT_NE(relative_uri_problem("a\\..\\b").find("backslash"), std::string::npos);
  EXPECT_NE(relative_uri_problem("a%00b").find("NUL"), std::string::npos);
  EXPECT_EQ(relative_uri_problem(""), "is empty");
}

TEST(BundleUri, DecodesPercentEscapes) {
  EXPECT_EQ(uri_path("my%20scan%2Fa.bin"), "my scan/a.bin");
  EXPECT_EQ(uri_path("100%"), "100%");
  EXPECT_EQ(uri_path("%zz"), "%zz");
}

TEST(BundleUri, ConfinedFilesAreRegularFilesInsideTheFolderWithLinksResolved) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("texmesh_confined_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "bundle" / "sub");
  std::ofstream(root / "bundle" / "sub" / "a.bin") << "a";
  std::ofstream(root / "outside.bin") << "b";
  fs::create_symlink(root / "outside.bin", root / "bundle" / "out.bin");
  fs::create_symlink(root / "bundle" / "sub" / "a.bin", root / "bundle" / "in.bin");
  fs::create_directory_symlink(root, root / "bundle" / "up");  // a folder link that leaves
  fs::create_directory_symlink(root / "bundle" / "sub", root / "bundle" / "alias");  // one that stays
  ASSERT_EQ(::mkfifo((root / "bundle" / "fifo.bin").c_str(), 0600), 0);
  const fs::path bundle = root / "bundle";
  // One answer whether each file is checked alone or after others in a ConfinedFolder that has seen
  // "sub" (the order matters: "sub/a.bin" first puts "sub" among the directories it trusts).
  ConfinedFolder many(bundle);
  auto both = [&](const fs::path& file) {
    const std::string alone = confined_file_problem(bundle, file);
    EXPECT_EQ(many.problem(file), alone) << file;
    return alone;
  };
  EXPECT_EQ(both(bundle / "sub" / "a.bin"), "");
  EXPECT_EQ(both(bundle / "in.bin"), "") << "a link that stays inside is fine";
  EXPECT_NE(both(bundle / "out.bin").find("outside the bundle's folder"), std::string::npos);
  EXPECT_NE(both(bundle / ".." / "outside.bin").find("outside the bundle's folder"), std::string::npos);
  EXPECT_NE(both(bundle / "up" / "outside.bin").find("outside the bundle's folder"), std::string::npos);
  EXPECT_EQ(both(bundle / "alias" / "a.bin"), "");
  EXPECT_NE(both(bundle / "sub" / ".." / ".." / "outside.bin").find("outside the bundle's folder"), std::string::npos);
  EXPECT_EQ(both(bundle / "sub" / "a.bin" / "x"), "not found") << "a file is not a folder";
  EXPECT_EQ(both(bundle / "fifo.bin"), "is not a regular file");
  EXPECT_EQ(both(bundle / "sub"), "is not a regular file");
  EXPECT_EQ(both(bundle / "missing.bin"), "not found");
  EXPECT_EQ(both(bundle / "sub" / "missing.bin"), "not found");
  std::uint64_t size = 0;
  EXPECT_EQ(many.problem(bundle / "sub" / "a.bin", &size), "");
  EXPECT_EQ(size, 1u);
  EXPECT_EQ(many.problem(bundle / "in.bin", &size), "");
  EXPECT_EQ(size, 1u) << "the size of what a link inside names";
  fs::remove_all(root);
}

}  // namespace
}  // namespace texmesh
