#include "talus/engine/runner.hpp"

#include <chrono>

#include <fmt/format.h>

#include "talus/core/error.hpp"
#include "talus/core/stop_signal.hpp"

namespace talus::engine {

RunResult run_until(Simulation& sim, double end_time, const Loop& loop) {
  const auto start = std::chrono::steady_clock::now();
  RunResult r;
  auto so_far = [&] {
    r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  auto notify = [&] {
    ScopedPhase timer(sim.phase_times(), Phase::kObservers);
    for (Observer* o : loop.observers) {
      if (o->trigger().fire(sim.step_count(), sim.time(), sim.settings().time_step))
        o->observe(sim);
    }
  };
  if (sim.step_count() == 0) notify();
  // Stop at the step nearest end_time (half a step of tolerance against rounding).
  const double dt = sim.settings().time_step;
  while (sim.time() < end_time - 0.5 * dt) {
    r.particle_steps += static_cast<double>(sim.mobile_count());
    try {
      sim.step();
      ++r.steps;
      ScopedPhase timer(sim.phase_times(), Phase::kUpdaters);
      for (Updater* u : loop.updaters) u->update(sim);
    } catch (const core::SimulationError& e) {
      if (!loop.checkpoint) throw;
      throw core::SimulationError(
          fmt::format("{}\n{}", e.what(), loop.checkpoint->write_failure(sim, so_far())));
    }
    notify();
    if (loop.done && loop.done(sim)) break;
    // A checkpoint holds a state from which the run goes on: after the end test, so that a
    // resumed run does not skip it.
    // Every rank of a split run stops at one step.
    const bool stop = agrees_now(sim) && sim.any_rank(core::stop_requested());
    if (loop.checkpoint && (stop || loop.checkpoint->due(sim))) {
      ScopedPhase timer(sim.phase_times(), Phase::kObservers);
      loop.checkpoint->write(sim, so_far());
    }
    if (stop) {
      r.interrupted = true;
      break;
    }
  }
  if (loop.finish_observers) {
    ScopedPhase timer(sim.phase_times(), Phase::kObservers);
    // The state the run ended in, before the observers close their files: a later run can go
    // on from it to a later end time.
    if (loop.checkpoint && !r.interrupted) loop.checkpoint->write_at_end(sim, so_far());
    for (Observer* o : loop.observers) o->finish(sim);
  }
  so_far();
  return r;
}

}  // namespace talus::engine
