#pragma once
// Work split into contiguous blocks, one per thread, whose results are joined in block order:
// what makes a parallel pass give the same result on any thread count.

#include <cstddef>

#include <omp.h>

namespace talus::core {

// Runs body(block, lo, hi) on a team of up to `teams` threads, each on one contiguous block
// [lo, hi) of [0, n), split evenly. Returns how many blocks there were (OpenMP may give
// fewer threads than asked for): per-block results 0 .. blocks-1 are then joined in order.
template <class Body>
std::size_t in_blocks(std::size_t n, int teams, Body&& body) {
  std::size_t blocks = 1;
#pragma omp parallel num_threads(teams)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
#pragma omp single
    blocks = nt;
    body(t, n * t / nt, n * (t + 1) / nt);
  }
  return blocks;
}

}  // namespace talus::core
