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

#include "talus/engine/checkpoints.hpp"

namespace talus::run {

class Checkpointer : public engine::Checkpoints {
 public:
  Checkpointer(std::filesystem::path dir, engine::CheckpointSpec spec, std::string fingerprint);

  bool due(const engine::Simulation& sim) override;
  // Writes a checkpoint of the state now; returns its file.
  std::filesystem::path write(const engine::Simulation& sim,
                              const engine::RunResult& so_far) override;
  // As write, unless the case's [checkpoint] at_end is false.
  void write_at_end(const engine::Simulation& sim, const engine::RunResult& so_far) override;
  // After a failed step: the state as it failed (failed.tck, which --resume never picks) and
  // its particles for ParaView (failed.vtp). Returns what was written, for the message.
  std::string write_failure(const engine::Simulation& sim,
                            const engine::RunResult& so_far) override;

  const std::filesystem::path& dir() const { return dir_; }
  const std::string& fingerprint() const { return fingerprint_; }

 private:
  std::filesystem::path dir_;
  engine::CheckpointSpec spec_;
  std::string fingerprint_;
  double next_time_ = -1.0;  // simulated time of the next one (set on first use)
  std::chrono::steady_clock::time_point last_wall_;
  std::filesystem::path last_;  // the newest written, named in a failure's message
};

}  // namespace talus::run
