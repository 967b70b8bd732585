// The heap a conversion runs on (docs/benchmarks.md, "Whole conversion"): on transparent huge pages, and
// keeping what it frees for reuse. `convert` sets both up; `bench_lod` runs the level chain on the same.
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

// A conversion allocates and frees buffers of megabytes at every stage (a 2048^2 texture's texel
// weights alone are 32 MB). glibc gives such blocks back to the kernel when freed, and every page of
// the next one faults in afresh: 0.1 s of the Smithsonian scan's 1.85 s (docs/benchmarks.md). Blocks up
// to 32 MiB (glibc's largest threshold) come from the heap instead, and the heap is not trimmed; the
// process ends when the conversion does, so what it keeps costs nothing after (peak RSS +5 MB there).
void keep_freed_memory_for_reuse();

}  // namespace texmesh::cli
