// Parallel efficiency on a shared machine: one run of a case that switches between 1 and 2
// threads every SEGMENT steps and times each stretch. On the development VM the speed of the
// same binary moves by a third within seconds (bench/README.md), so two separate runs, one on
// each thread count, compare two different machines; stretches of some tens of milliseconds,
// side by side, compare the same one. The forces do not depend on the thread count, so the
// run is the case's own whatever the switching.
// Usage: talus_scaling_bench CASE [steps] [segment] [warm-up steps]

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <vector>

#include "talus/config/case_file.hpp"
#include "talus/run/run_case.hpp"

namespace {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: talus_scaling_bench CASE [steps] [segment] [warm-up steps]\n");
    return 2;
  }
  const int steps = argc > 2 ? std::atoi(argv[2]) : 6000;
  const int segment = argc > 3 ? std::atoi(argv[3]) : 50;
  const int warmup = argc > 4 ? std::atoi(argv[4]) : 200;
  if (steps < 4 * segment || segment < 2 || warmup < 0) {
    fmt::print(stderr,
               "talus_scaling_bench: needs steps >= 4 segments and a segment of 2 or more\n");
    return 2;
  }
  if (omp_get_num_procs() < 2) {
    fmt::print("scaling: skipped, {} core\n", omp_get_num_procs());
    return 0;
  }
  try {
    const talus::config::Case c = talus::config::load_case(argv[1]);
    talus::engine::Simulation s = talus::run::build_simulation(c);
    omp_set_num_threads(2);
    for (int n = 0; n < warmup; ++n) s.step();
    // Pairs of stretches, 1 then 2 threads and 2 then 1 in turn, so that a machine speeding
    // up or slowing down over a pair favours neither. The step after a switch (the other
    // thread woken, the blocks planned afresh) is not timed.
    std::vector<double> t1, t2, ratio;
    // Per phase and thread count (index 1 or 2), the seconds of the timed steps.
    constexpr std::size_t kPhases = talus::engine::kPhaseNames.size();
    double phase[3][kPhases] = {};
    const int pairs = steps / (2 * segment);
    for (int k = 0; k < pairs; ++k) {
      double t[3] = {0.0, 0.0, 0.0};
      for (int half = 0; half < 2; ++half) {
        const int threads = (k + half) % 2 == 0 ? 1 : 2;
        omp_set_num_threads(threads);
        s.step();
        const talus::engine::PhaseTimes before = s.phase_times();
        const auto a = std::chrono::steady_clock::now();
        for (int n = 1; n < segment; ++n) s.step();
        t[threads] = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
        for (std::size_t q = 0; q < kPhases; ++q) {
          const auto ph = static_cast<talus::engine::Phase>(q);
          phase[threads][q] += s.phase_times().seconds(ph) - before.seconds(ph);
        }
      }
      t1.push_back(t[1]);
      t2.push_back(t[2]);
      ratio.push_back(t[1] / (2.0 * t[2]));
    }
    double sum1 = 0.0, sum2 = 0.0;
    for (std::size_t k = 0; k < t1.size(); ++k) {
      sum1 += t1[k];
      sum2 += t2[k];
    }
    const double per_step = static_cast<double>(pairs) * (segment - 1);
    fmt::print(
        "scaling of {}: {} particles, {} pairs of {}-step stretches on 1 and 2 threads, side by "
        "side\n",
        argv[1], s.particles().size(), pairs, segment);
    fmt::print("  a step: {:.1f} us on 1 thread, {:.1f} us on 2 (all stretches)\n",
               1e6 * sum1 / per_step, 1e6 * sum2 / per_step);
    fmt::print(
        "  parallel efficiency {:.0f} % over all stretches; per pair median {:.0f} %, "
        "quartiles {:.0f}-{:.0f} %\n",
        100.0 * sum1 / (2.0 * sum2), 100.0 * quantile(ratio, 0.5), 100.0 * quantile(ratio, 0.25),
        100.0 * quantile(ratio, 0.75));
    for (std::size_t q = 0; q < kPhases; ++q) {
      if (phase[1][q] < 1e-3 * sum1) continue;  // a phase of no weight here
      fmt::print("  {:<12} {:7.1f} us a step on 1 thread, {:7.1f} on 2: {:.0f} %\n",
                 talus::engine::kPhaseNames[q], 1e6 * phase[1][q] / per_step,
                 1e6 * phase[2][q] / per_step, 100.0 * phase[1][q] / (2.0 * phase[2][q]));
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "talus_scaling_bench: {}\n", e.what());
    return 1;
  }
  return 0;
}
