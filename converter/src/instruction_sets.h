// Hot loops built for more than one x86-64 instruction set, the best one chosen at load time (GCC's
// function multi-versioning): the binaries stay runnable on any x86-64 while AVX2 machines get twice
// the lanes.
#pragma once

#if defined(__x86_64__)
#define TEXMESH_FOR_EACH_X86_LEVEL __attribute__((target_clones("avx2", "default")))
#else
#define TEXMESH_FOR_EACH_X86_LEVEL
#endif
