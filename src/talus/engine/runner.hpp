#pragma once
// Runs a simulation to an end time: after every step the updaters, then the observers.

#include <cstdint>
#include <functional>
#include <span>

#include "talus/engine/checkpoints.hpp"
#include "talus/engine/observer.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/engine/updater.hpp"

namespace talus::engine {

struct RunResult {
  std::uint64_t steps = 0;
  double wall_time = 0.0;       // s
  double particle_steps = 0.0;  // particles summed over steps
  bool interrupted = false;     // stopped early by SIGINT or SIGTERM
  double particle_steps_per_second() const {
    return wall_time > 0.0 ? particle_steps / wall_time : 0.0;
  }
  RunResult& operator+=(const RunResult& o) {
    steps += o.steps;
    wall_time += o.wall_time;
    particle_steps += o.particle_steps;
    interrupted = interrupted || o.interrupted;
    return *this;
  }
};

// A split run's ranks agree on what only a clock or a signal says (a stop, a checkpoint due by
// wall time) every this many steps, each agreement a reduction: at most that many steps later
// than one process, which looks at every step.
inline constexpr std::uint64_t kAgreeEvery = 16;
inline bool agrees_now(const Simulation& sim) {
  return !sim.domain() || sim.step_count() % kAgreeEvery == 0;
}

struct Loop {
  std::span<Updater* const> updaters;
  std::span<Observer* const> observers;
  // Checked after each step; true ends the run early.
  std::function<bool(const Simulation&)> done;
  // Observers' finish() is called at the end, after a last checkpoint (false for a phase
  // followed by another).
  bool finish_observers = true;
  // Writes checkpoints when due and when a signal stops the run (none when null).
  Checkpoints* checkpoint = nullptr;
};

RunResult run_until(Simulation& sim, double end_time, const Loop& loop);

inline RunResult run_until(Simulation& sim, double end_time, std::span<Observer* const> observers) {
  return run_until(sim, end_time, Loop{{}, observers, {}, true, nullptr});
}

}  // namespace talus::engine
