#pragma once
// Counter-based random numbers (SplitMix64): the state is one counter, so a stream is fully
// determined by its seed and how many numbers were drawn, and can be saved as one integer.

#include <cstdint>

namespace talus::core {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : counter_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (counter_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return next() % n; }

  std::uint64_t state() const { return counter_; }
  // The stream from a saved state() on: the numbers the saved stream would have drawn next.
  static Rng from_state(std::uint64_t state) { return Rng(state); }

 private:
  std::uint64_t counter_;
};

}  // namespace talus::core
