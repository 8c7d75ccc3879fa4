#pragma once
// Observers read the simulation when their trigger fires and keep their own tallies and
// files; they never change it (they get a const reference). Writers are observers too. Each
// has a name, unique in its run, under which a checkpoint keeps its state.

#include <span>
#include <string>

#include "talus/core/archive.hpp"
#include "talus/engine/trigger.hpp"

namespace talus::engine {

class Simulation;

class Observer {
 public:
  explicit Observer(Trigger trigger = Trigger::every_step()) : trigger_(trigger) {}
  virtual ~Observer() = default;

  // The name its state is checkpointed under: the case file's [output.NAME], "monitor-K".
  virtual std::string name() const = 0;
  // Called before the first step and after every step at which its trigger fires.
  virtual void observe(const Simulation& sim) = 0;
  // Called once when the run ends, to complete files.
  virtual void finish(const Simulation& sim) { (void)sim; }

  // Checkpoints: what the observer keeps between steps (tallies, file positions, random state),
  // so that a restored run goes on exactly as the saved one would have. Its trigger's state
  // is saved beside it (save_observers).
  virtual void save(core::ArchiveWriter& out) const { (void)out; }
  virtual void restore(core::ArchiveReader& in) { (void)in; }
  // Before a checkpoint saves it: a split run's observer whose tallies are spread over the
  // ranks collects them (every rank calls it at the same step).
  virtual void gather(const Simulation& sim) { (void)sim; }

  Trigger& trigger() { return trigger_; }
  const Trigger& trigger() const { return trigger_; }

  // The simulation time the observer's files count time from: 0, or an event's (a chute's
  // release, so that every file of a chute run counts from it, the settling before it
  // negative). Checkpointed with the trigger.
  void set_time_origin(double t) { origin_ = t; }
  // An event the run's files count from (a chute's release): by default the time origin; an
  // observer whose series starts there does more (SegregationWriter).
  virtual void restart_at(double t) { set_time_origin(t); }
  double time_origin() const { return origin_; }
  double time_of(double sim_time) const { return sim_time - origin_; }

 private:
  Trigger trigger_;
  double origin_ = 0.0;
};

// The observers' states for a checkpoint, each under its name with its trigger's.
void save_observers(core::ArchiveWriter& out, std::span<const Observer* const> observers);
// Restores each observer from the state saved under its name, whatever the order; throws
// core::ArchiveError when a saved name is not among them, or one of them has no saved state.
void restore_observers(core::ArchiveReader& in, std::span<Observer* const> observers);

}  // namespace talus::engine
