#pragma once
// Runs a simulation to an end time, calling the observers after every step.

#include <cstdint>
#include <span>

#include "talus/sim/observer.hpp"
#include "talus/sim/simulation.hpp"

namespace talus::sim {

struct RunResult {
  std::uint64_t steps = 0;
  double wall_time = 0.0;       // s
  double particle_steps = 0.0;  // particles summed over steps
  double particle_steps_per_second() const {
    return wall_time > 0.0 ? particle_steps / wall_time : 0.0;
  }
};

RunResult run_until(Simulation& sim, double end_time, std::span<Observer* const> observers);

}  // namespace talus::sim
