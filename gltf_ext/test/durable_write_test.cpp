#include "texmesh/durable_write.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "texmesh/gltf_file.h"
#include "texmesh/user_error.h"

namespace texmesh {
namespace {

namespace fs = std::filesystem;

// /dev/full fails every write with ENOSPC: the disk-full case without filling a disk.
bool have_dev_full() { return fs::exists("/dev/full"); }

TEST(DurableWrite, AFullDiskIsAnErrorNamingTheFile) {
  if (!have_dev_full()) GTEST_SKIP() << "no /dev/full on this machine";
  const std::vector<std::uint8_t> bytes(100000, 7);
  try {
    write_file_durably("/dev/full", bytes);
    FAIL() << "a write to a full device succeeded";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write (No space left on device)"), std::string::npos) << e.what();
  }
}

TEST(DurableWrite, SaveGltfChecksItsWritesForGlb) {
  if (!have_dev_full()) GTEST_SKIP() << "no /dev/full on this machine";
  tinygltf::Model model;
  model.asset.version = "2.0";
  tinygltf::Buffer buffer;
  buffer.data.assign(93000, 1);
  model.buffers.push_back(buffer);
  EXPECT_THROW(save_gltf(model, "/dev/full", true), UserError);
}

TEST(DurableWrite, WritesTheBytes) {
  const fs::path p = fs::temp_directory_path() / ("texmesh_durable_" + std::to_string(::getpid()));
  const std::vector<std::uint8_t> bytes{1, 2, 3, 4, 5};
  write_file_durably(p, bytes);
  std::ifstream in(p, std::ios::binary);
  EXPECT_EQ(std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()), bytes);
  fs::remove(p);
  EXPECT_THROW(write_file_durably(fs::temp_directory_path() / "no-such-folder" / "x", bytes), UserError);
}

}  // namespace
}  // namespace texmesh
