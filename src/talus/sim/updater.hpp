#pragma once
// Updaters change the simulation between steps in ways the step itself does not: inserting
// particles, removing them at the exit. Unlike observers they get a mutable reference.

namespace talus::sim {

class Simulation;

class Updater {
 public:
  virtual ~Updater() = default;
  virtual void update(Simulation& sim) = 0;
};

}  // namespace talus::sim
