#pragma once
// Observers read the simulation after each step and keep their own tallies and files; they
// never change it (they get a const reference). Writers are observers too.

#include "talus/core/archive.hpp"

namespace talus::engine {

class Simulation;

class Observer {
 public:
  virtual ~Observer() = default;
  // Called once before the first step and after every step.
  virtual void observe(const Simulation& sim) = 0;
  // Called once when the run ends, to complete files.
  virtual void finish(const Simulation& sim) { (void)sim; }

  // Checkpoints: what the observer keeps between steps (tallies, file positions, random state),
  // so that a restored run goes on exactly as the saved one would have.
  virtual void save(core::ArchiveWriter& out) const { (void)out; }
  virtual void restore(core::ArchiveReader& in) { (void)in; }
};

}  // namespace talus::engine
