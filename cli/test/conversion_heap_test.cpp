// The tunable a conversion restarts itself with: added to what the user set, never over their word.
#include <gtest/gtest.h>

#include "conversion_heap.h"

namespace texmesh::cli {
namespace {

TEST(HugePages, TheTunableIsAddedToWhatIsSet) {
  EXPECT_EQ(tunables_with_huge_pages(nullptr), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunables_with_huge_pages(""), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.check=3"), "glibc.malloc.check=3:glibc.malloc.hugetlb=1");
}

TEST(HugePages, TheUsersOwnSettingStandsSoTheRestartHappensOnce) {
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.hugetlb=0"), std::nullopt);
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.check=3:glibc.malloc.hugetlb=1"), std::nullopt);
}

}  // namespace
}  // namespace texmesh::cli
