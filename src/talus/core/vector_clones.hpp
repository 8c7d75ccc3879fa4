#pragma once
// TALUS_VECTOR_CLONES on a function compiles it once for each of the x86-64 levels with wide
// vectors (AVX-512, AVX2) besides the baseline, and picks one at load time by what the CPU
// has (GCC function multi-versioning). A binary built on one machine therefore runs on any
// x86-64 and uses the widest vectors there. The build turns off floating-point contraction
// (-ffp-contract=off), so the clones give the same bits as the baseline: a fused multiply-add
// would round differently.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define TALUS_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define TALUS_VECTOR_CLONES
#endif

// TALUS_IVDEP before a loop: its iterations do not depend on each other through memory (the
// lanes' arrays do not overlap), so GCC need not guard the vector loop with overlap checks.
#if defined(__GNUC__) && !defined(__clang__)
#define TALUS_IVDEP _Pragma("GCC ivdep")
#else
#define TALUS_IVDEP
#endif
