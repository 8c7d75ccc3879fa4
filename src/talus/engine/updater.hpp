#pragma once
// Updaters change the simulation between steps in ways the step itself does not: inserting
// particles, removing them at the exit. Unlike observers they get a mutable reference.

#include "talus/core/archive.hpp"

namespace talus::engine {

class Simulation;

class Updater {
 public:
  virtual ~Updater() = default;
  virtual void update(Simulation& sim) = 0;

  // Checkpoints: what the updater keeps between steps (tallies, file positions, random state),
  // so that a restored run goes on exactly as the saved one would have.
  virtual void save(core::ArchiveWriter& out) const { (void)out; }
  virtual void restore(core::ArchiveReader& in) { (void)in; }
};

}  // namespace talus::engine
