#include "talus/sim/runner.hpp"

#include <chrono>

namespace talus::sim {

RunResult run_until(Simulation& sim, double end_time, std::span<Observer* const> observers) {
  const auto start = std::chrono::steady_clock::now();
  RunResult r;
  auto notify = [&] {
    ScopedPhase timer(sim.phase_times(), Phase::kObservers);
    for (Observer* o : observers) o->observe(sim);
  };
  if (sim.step_count() == 0) notify();
  // Stop at the step nearest end_time (half a step of tolerance against rounding).
  const double dt = sim.settings().time_step;
  while (sim.time() < end_time - 0.5 * dt) {
    r.particle_steps += static_cast<double>(sim.particles().size());
    sim.step();
    ++r.steps;
    notify();
  }
  {
    ScopedPhase timer(sim.phase_times(), Phase::kObservers);
    for (Observer* o : observers) o->finish(sim);
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace talus::sim
