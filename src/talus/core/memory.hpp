#pragma once
// How much memory a simulation takes and how much the machine has: a case too big for the
// machine is refused before it allocates, naming the estimate, instead of ending in an
// allocation failure minutes (and gigabytes of swap) later.

#include <cstdint>
#include <fstream>
#include <string>

namespace talus::core {

// A simulation's resident memory per particle (its state, neighbour list, contact arrays and
// a chute run's records), from the peak memory of case runs (bench/README.md session 15: 0.9
// kB per particle in a dense bed, 1.3 kB in the paper's chute), rounded up; and the program's
// own, before any particle.
inline constexpr double kBytesPerParticle = 1536.0;
inline constexpr double kBaseBytes = 8.0e6;

inline double estimated_memory(double particles) {
  return kBaseBytes + kBytesPerParticle * particles;
}

// MemAvailable of /proc/meminfo in bytes: what new allocations can have without swapping; 0
// when it cannot be read.
inline double available_memory() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  double kb = 0.0;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return 0.0;
}

}  // namespace talus::core
