// Whole-engine speed on the dense bed: particle-steps per second and time per phase.
// Usage: talus_dense_bench [steps] [threads]

#include <fmt/format.h>
#include <omp.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>

#include "dense_bed.hpp"

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 5000;
  if (argc > 2) omp_set_num_threads(std::atoi(argv[2]));
  talus::engine::Simulation s = talus::bench::dense_bed();
  const talus::engine::PhaseTimes before = s.phase_times();
  const auto t0 = std::chrono::steady_clock::now();
  for (int n = 0; n < steps; ++n) s.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double ps = static_cast<double>(s.particles().size()) * steps;
  fmt::print("dense bed: {} particles, {} steps, {} threads, {} contacts, {} neighbour builds\n",
             s.particles().size(), steps, omp_get_max_threads(), s.contact_count(),
             s.neighbor_builds());
  fmt::print("wall time {:.3f} s, {:.4g} particle-steps/s\n", wall, ps / wall);
  for (std::size_t k = 0; k < talus::engine::kPhaseNames.size(); ++k) {
    const auto p = static_cast<talus::engine::Phase>(k);
    const double sec = s.phase_times().seconds(p) - before.seconds(p);
    fmt::print("  {:<12} {:8.3f} s  {:5.1f} %\n", talus::engine::kPhaseNames[k], sec,
               100.0 * sec / wall);
  }
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  fmt::print("peak memory {} kB\n", use.ru_maxrss);
  return 0;
}
