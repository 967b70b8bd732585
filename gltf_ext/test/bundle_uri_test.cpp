#include "texmesh/bundle_uri.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace texmesh
