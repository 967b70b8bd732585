// Transparent huge pages for a conversion's heap (docs/benchmarks.md, "Whole conversion").
#pragma once

#include <optional>
#include <string>

namespace texmesh::cli {

// GLIBC_TUNABLES with glibc's huge-page heap added (glibc.malloc.hugetlb=1) to `current` (null: unset),
// or nullopt when `current` already says something about it (the user's word stands).
std::optional<std::string> tunables_with_huge_pages(const char* current);

// A conversion first-touches hundreds of megabytes, one page fault per 4 KB page: on the Smithsonian
// scan 27 000 faults and 0.14 s of 1.53 s, against 5 000 with glibc's heaps on 2 MB pages. glibc reads
// its tunables before main, so this starts the program again, once, in the same process (same pid, same
// start time: the user's clock still counts from the first start) with the tunable set. Returns only when
// that is not needed or not possible (then the conversion runs as it is).
void restart_with_huge_pages(char** argv);

}  // namespace texmesh::cli
