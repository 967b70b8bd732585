#include "conversion_heap.h"

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

namespace texmesh::cli {

std::optional<std::string> tunables_with_huge_pages(const char* current) {
  constexpr const char* kTunable = "glibc.malloc.hugetlb";
  if (current && std::strstr(current, kTunable)) return std::nullopt;
  const std::string setting = std::string(kTunable) + "=1";
  return current && *current ? std::string(current) + ":" + setting : setting;
}

void restart_with_huge_pages(char** argv) {
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> wanted = tunables_with_huge_pages(current);
  if (!wanted || !argv) return;
  const std::optional<std::string> before = current ? std::optional<std::string>(current) : std::nullopt;
  if (setenv("GLIBC_TUNABLES", wanted->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Still here: no /proc, or the program cannot be run again. Leave the environment as it was.
  if (before) setenv("GLIBC_TUNABLES", before->c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
}

void keep_freed_memory_for_reuse() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace texmesh::cli
