#pragma once
// Work split into contiguous blocks, one per thread, whose results are joined in block order:
// what makes a parallel pass give the same result on any thread count.

#include <algorithm>
#include <cstddef>
#include <utility>

#include <omp.h>

namespace talus::core {

// Whether a loop over n items is worth a team of threads: not below `min` items, where
// starting the team costs more than the loop, and not with one thread, since even a team of
// one costs the start of a parallel region, which is not small beside the few microseconds a
// loop of a step takes.
inline bool worth_a_team(std::size_t n, std::size_t min) {
  return n >= min && omp_get_max_threads() > 1;
}

// How many threads a block-wise pass over n items gets (in_blocks): all of them when it is
// worth a team, else 1.
inline int team_for(std::size_t n, std::size_t min) {
  return worth_a_team(n, min) ? omp_get_max_threads() : 1;
}

// Runs body(i) for every i in [0, n): on a team of threads when `on_team`, else as a plain
// loop on this thread. Not a `parallel for` with an `if` clause: that still calls into
// libgomp, which takes a futex system call per region even with the clause false.
template <class Body>
void for_each_index(std::size_t n, bool on_team, Body&& body) {
  if (!on_team) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) body(i);
}

// The sum of term(i) over [0, n), as for_each_index runs it.
template <class T, class Term>
T sum_over(std::size_t n, bool on_team, Term&& term) {
  T s{};
  if (!on_team) {
    for (std::size_t i = 0; i < n; ++i) s += term(i);
    return s;
  }
#pragma omp parallel for schedule(static) reduction(+ : s)
  for (std::size_t i = 0; i < n; ++i) s += term(i);
  return s;
}

// The largest of term(i) over [0, n) and T{}, as for_each_index runs it.
template <class T, class Term>
T max_over(std::size_t n, bool on_team, Term&& term) {
  T m{};
  if (!on_team) {
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, term(i));
    return m;
  }
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, term(i));
  return m;
}

// Runs body(block, lo, hi) on a team of up to `teams` threads, each on one contiguous block
// [lo, hi) of [0, n): block t of nt starts at start(t, nt), which must be 0 for t = 0, n for
// t = nt, and not decrease with t. Returns how many blocks there were (OpenMP may give fewer
// threads than asked for): per-block results 0 .. blocks-1 are then joined in order.
template <class Start, class Body>
std::size_t in_blocks_from(std::size_t n, int teams, Start&& start, Body&& body) {
  if (teams <= 1) {
    // One block, on this thread: even a team of one costs microseconds to start, and the
    // chute's loops take only tens of them.
    body(std::size_t{0}, std::size_t{0}, n);
    return 1;
  }
  std::size_t blocks = 1;
#pragma omp parallel num_threads(teams)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    if (t == 0) blocks = nt;  // read after the region
    body(t, t == 0 ? 0 : start(t, nt), t + 1 == nt ? n : start(t + 1, nt));
  }
  return blocks;
}

// The same, split into blocks of equal size.
template <class Body>
std::size_t in_blocks(std::size_t n, int teams, Body&& body) {
  return in_blocks_from(
      n, teams, [n](std::size_t t, std::size_t nt) { return n * t / nt; },
      std::forward<Body>(body));
}

// The results of body(lo, hi) over the blocks of [0, n), as in_blocks runs them on up to
// `teams` threads, joined in block order with R::join (into a default R).
template <class R, class Body>
R joined_over_blocks(std::size_t n, int teams, Body&& body) {
  constexpr int kMostBlocks = 64;
  R block[kMostBlocks];
  const std::size_t blocks =
      in_blocks(n, std::min(teams, kMostBlocks),
                [&](std::size_t t, std::size_t lo, std::size_t hi) { block[t] = body(lo, hi); });
  R all{};
  for (std::size_t t = 0; t < blocks; ++t) all.join(block[t]);
  return all;
}

}  // namespace talus::core
