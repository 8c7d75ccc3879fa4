#pragma once
// What the step loop asks of a run's checkpoints (engine::run_until): whether one is due, to
// write one, and to keep the state in which a step failed. The run's own save function
// archives its whole state (the simulation, updaters, observers, the stage it is in); the run
// layer's Checkpointer (run/checkpointer.hpp) writes that archive as files.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "talus/core/archive.hpp"

namespace talus::engine {

class Simulation;
struct RunResult;

// When checkpoints are written, and how many are kept.
struct CheckpointSpec {
  double every = 0.0;         // simulated s between checkpoints; 0: none by simulated time
  double every_wall = 600.0;  // wall-clock s between checkpoints; 0: none by wall time
  int keep = 2;               // newest checkpoints kept
  bool at_end = true;         // one when the run has finished, to go on from later
};

class Checkpoints {
 public:
  // Archives the run's state; `so_far` is the phase in progress (its steps and wall time).
  // Returns the run's step count over all its phases (and fill attempts, each a simulation
  // of its own that starts at step 0), which names the file: names then sort as the run went.
  using SaveFn = std::function<std::uint64_t(core::ArchiveWriter&, const RunResult& so_far)>;

  virtual ~Checkpoints() = default;
  void set_save(SaveFn save) { save_ = std::move(save); }
  virtual bool due(const Simulation& sim) = 0;
  // Writes a checkpoint of the state now; returns its file.
  virtual std::filesystem::path write(const Simulation& sim, const RunResult& so_far) = 0;
  // At the end of the run's last phase: one to go on from later, where wanted.
  virtual void write_at_end(const Simulation& sim, const RunResult& so_far) = 0;
  // After a failed step: the state as it failed, kept apart from the resumable checkpoints.
  // Returns what was written, for the message.
  virtual std::string write_failure(const Simulation& sim, const RunResult& so_far) = 0;

 protected:
  SaveFn save_;
};

}  // namespace talus::engine
