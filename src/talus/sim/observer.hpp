#pragma once
// Observers read the simulation after each step and keep their own tallies and files; they
// never change it (they get a const reference). Writers are observers too.

namespace talus::sim {

class Simulation;

class Observer {
 public:
  virtual ~Observer() = default;
  // Called once before the first step and after every step.
  virtual void observe(const Simulation& sim) = 0;
  // Called once when the run ends, to complete files.
  virtual void finish(const Simulation& sim) { (void)sim; }
};

}  // namespace talus::sim
