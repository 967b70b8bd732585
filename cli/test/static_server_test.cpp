// What `texmesh-gltf view` answers: files inside the served folders only, byte ranges, the index redirect.
#include "static_server.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace texmesh::cli {
namespace {

namespace fs = std::filesystem;

class StaticServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("static-server-test-" + std::to_string(::getpid()));
    fs::create_directories(root_ / "bundle" / "tiles");
    std::ofstream(root_ / "bundle" / "a.gltf") << "0123456789";
    std::ofstream(root_ / "secret.txt") << "outside";
    fs::create_symlink(root_ / "secret.txt", root_ / "bundle" / "link.txt");
    folders_ = {{"/bundle/", root_ / "bundle"}};
  }
  void TearDown() override { fs::remove_all(root_); }
  StaticAnswer get(const std::string& target, const std::string& range = "") { return resolve_request(folders_, "/web/viewer/index.html", target, range); }

  fs::path root_;
  std::vector<ServedFolder> folders_;
};

TEST_F(StaticServerTest, ServesFilesWithTheirType) {
  const StaticAnswer a = get("/bundle/a.gltf?x=1");
  EXPECT_EQ(a.status, 200);
  EXPECT_EQ(a.contentType, "model/gltf+json");
  EXPECT_EQ(a.length, 10u);
}

TEST_F(StaticServerTest, AnswersRangesAndRefusesUnsatisfiableOnes) {
  StaticAnswer a = get("/bundle/a.gltf", "bytes=2-5");
  EXPECT_EQ(a.status, 206);
  EXPECT_EQ(a.offset, 2u);
  EXPECT_EQ(a.length, 4u);
  a = get("/bundle/a.gltf", "bytes=8-");
  EXPECT_EQ(a.status, 206);
  EXPECT_EQ(a.length, 2u);
  a = get("/bundle/a.gltf", "bytes=7-100");  // clamped to the file, as HTTP says
  EXPECT_EQ(a.length, 3u);
  EXPECT_EQ(get("/bundle/a.gltf", "bytes=10-12").status, 416);
  EXPECT_EQ(get("/bundle/a.gltf", "bytes=5-2").status, 416);
  EXPECT_EQ(get("/bundle/a.gltf", "bytes=0-1,4-5").status, 416);
}

TEST_F(StaticServerTest, NothingOutsideTheFolders) {
  EXPECT_EQ(get("/bundle/../secret.txt").status, 404);
  EXPECT_EQ(get("/bundle/%2e%2e/secret.txt").status, 404);
  EXPECT_EQ(get("/bundle/..%2fsecret.txt").status, 404);
  EXPECT_EQ(get("/bundle/link.txt").status, 404);  // a link out of the folder
  EXPECT_EQ(get("/bundle/tiles").status, 404);     // a folder is not a file
  EXPECT_EQ(get("/other/a.gltf").status, 404);
  EXPECT_EQ(get("/bundle/a%00.gltf").status, 400);
}

TEST_F(StaticServerTest, TheRootRedirectsToTheViewer) {
  const StaticAnswer a = get("/");
  EXPECT_EQ(a.status, 302);
  EXPECT_EQ(a.location, "/web/viewer/index.html");
}

}  // namespace
}  // namespace texmesh::cli
