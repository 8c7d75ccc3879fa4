#pragma once
// Periodic checkpoints of a run: when one is due (an interval of simulated time, or of wall
// time), the run's own save function archives its whole state (the simulation, updaters,
// observers, the stage it is in) and the archive is written as a checkpoint file. The loop
// also writes one when a signal stops the run, and a separate, non-resumable one of the
// state in which a step failed.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "talus/core/archive.hpp"

namespace talus::sim {

class Simulation;
struct RunResult;

struct CheckpointSpec {
  double every = 0.0;         // simulated s between checkpoints; 0: none by simulated time
  double every_wall = 600.0;  // wall-clock s between checkpoints; 0: none by wall time
  int keep = 2;               // newest checkpoints kept
};

class Checkpointer {
 public:
  // Archives the run's state; `so_far` is the phase in progress (its steps and wall time).
  // Returns the run's step count over all its phases (and fill attempts, each a simulation
  // of its own that starts at step 0), which names the file: names then sort as the run went.
  using SaveFn = std::function<std::uint64_t(core::ArchiveWriter&, const RunResult& so_far)>;

  Checkpointer(std::filesystem::path dir, CheckpointSpec spec, std::string fingerprint);

  void set_save(SaveFn save) { save_ = std::move(save); }
  bool due(const Simulation& sim);
  // Writes a checkpoint of the state now; returns its file.
  std::filesystem::path write(const Simulation& sim, const RunResult& so_far);
  // After a failed step: the state as it failed (failed.tck, which --resume never picks) and
  // its particles for ParaView (failed.vtp). Returns what was written, for the message.
  std::string write_failure(const Simulation& sim, const RunResult& so_far);

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& fingerprint() const { return fingerprint_; }

 private:
  std::filesystem::path dir_;
  CheckpointSpec spec_;
  std::string fingerprint_;
  SaveFn save_;
  double next_time_ = -1.0;  // simulated time of the next one (set on first use)
  std::chrono::steady_clock::time_point last_wall_;
  std::filesystem::path last_;  // the newest written, named in a failure's message
};

}  // namespace talus::sim
