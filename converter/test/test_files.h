// Helpers for tests that need files: a fresh temporary folder, and the shared data folder if present.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "texmesh/progress.h"

namespace texmesh::test {

inline std::filesystem::path shared_data() { return std::filesystem::path(TEXMESH_SHARED_DATA); }

// A whole file's bytes (empty when it cannot be read).
inline std::vector<std::uint8_t> file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Skips the calling test with a clear message when ../shared is not beside the checkout.
#define TEXMESH_REQUIRE_SHARED_DATA()                                                                 \
  do {                                                                                                \
    if (!std::filesystem::is_directory(::texmesh::test::shared_data()))                               \
      GTEST_SKIP() << "needs the shared test data at " << ::texmesh::test::shared_data().string()     \
                   << " (../shared beside the checkout); skipped";                                    \
  } while (0)

// A progress sink that keeps notices, to assert on what the user is told.
class RecordingProgress final : public ::texmesh::Progress {
 public:
  void begin(std::string_view, std::uint64_t) override {}
  void advance(std::uint64_t) override {}
  void end() override {}
  void notice(std::string_view m) override { notices.emplace_back(m); }
  bool said(const std::string& part) const {
    for (const auto& n : notices)
      if (n.find(part) != std::string::npos) return true;
    return false;
  }
  std::vector<std::string> notices;
};

class TempDir {
 public:
  TempDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "texmesh-test-XXXXXX").string();
    path_ = mkdtemp(templ.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& content) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace texmesh::test
