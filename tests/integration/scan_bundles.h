// The bundles of the shared scans that the convert_scans test makes once for every test that needs one
// (tests/scripts/convert_scans.sh lays them out); tests that use them are registered with SCAN_BUNDLES.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace texmesh::test {

inline std::filesystem::path scan_bundles() { return std::filesystem::path(TEXMESH_TEST_BUNDLES); }

// Skips the calling test with a clear message when convert_scans has not made the bundle at `core`
// (no ../shared beside the checkout, or the test was run without its fixture).
#define TEXMESH_REQUIRE_SCAN_BUNDLE(core)                                                                  \
  do {                                                                                                     \
    if (!std::filesystem::is_regular_file(core))                                                           \
      GTEST_SKIP() << "needs " << std::filesystem::path(core).string()                                     \
                   << ", which the convert_scans test makes from ../shared (run the test with ctest); skipped"; \
  } while (0)

}  // namespace texmesh::test
