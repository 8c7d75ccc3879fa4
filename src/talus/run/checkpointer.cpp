#include "talus/run/checkpointer.hpp"

#include <fmt/format.h>

#include <cmath>

#include "talus/engine/runner.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/io/checkpoint_file.hpp"
#include "talus/output/vtk_writer.hpp"

namespace talus::run {

Checkpointer::Checkpointer(std::filesystem::path dir, engine::CheckpointSpec spec,
                           std::string fingerprint)
    : dir_(std::move(dir)),
      spec_(spec),
      fingerprint_(std::move(fingerprint)),
      last_wall_(std::chrono::steady_clock::now()) {}

bool Checkpointer::due(const engine::Simulation& sim) {
  if (spec_.every > 0.0) {
    // On the grid k * every, so that a resumed run checkpoints where the first would have;
    // afresh when the time went back (a fill attempt's new simulation).
    if (next_time_ < 0.0 || sim.time() + spec_.every < next_time_)
      next_time_ = (std::floor(sim.time() / spec_.every) + 1.0) * spec_.every;
    if (sim.time() >= next_time_ - 0.5 * sim.settings().time_step) return true;
  }
  if (spec_.every_wall > 0.0) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_wall_).count();
    // The ranks of a split run write together: when the first of them is due.
    return engine::agrees_now(sim) && sim.any_rank(elapsed >= spec_.every_wall);
  }
  return false;
}

std::filesystem::path Checkpointer::write(const engine::Simulation& sim,
                                          const engine::RunResult& so_far) {
  core::ArchiveWriter a;
  const std::uint64_t run_step = save_(a, so_far);
  // A split run's ranks all save (they gather the state to rank 0), and rank 0 writes.
  if (!sim.domain() || sim.domain()->rank() == 0)
    last_ = io::write_checkpoint(dir_, run_step, fingerprint_, a.data(), spec_.keep);
  last_wall_ = std::chrono::steady_clock::now();
  if (spec_.every > 0.0)
    next_time_ = (std::floor(sim.time() / spec_.every + 0.5) + 1.0) * spec_.every;
  return last_;
}

void Checkpointer::write_at_end(const engine::Simulation& sim, const engine::RunResult& so_far) {
  if (spec_.at_end) write(sim, so_far);
}

std::string Checkpointer::write_failure(const engine::Simulation& sim,
                                        const engine::RunResult& so_far) {
  // A split run's step failed on one rank, whose others do not wait to gather a state.
  if (sim.domain())
    return last_.empty() ? "a run split over ranks keeps no failed state"
                         : fmt::format(
                               "a run split over ranks keeps no failed state; the last "
                               "good checkpoint is {}",
                               last_.string());
  core::ArchiveWriter a;
  const std::uint64_t run_step = save_(a, so_far);
  std::filesystem::create_directories(dir_);
  io::write_file_atomically(dir_ / "failed.tck",
                            io::encode_checkpoint(run_step, fingerprint_, a.data()));
  io::write_file_atomically(dir_ / "failed.vtp", output::particles_vtp(sim));
  std::string s = fmt::format("the failed state is in {} (for ParaView: {})",
                              (dir_ / "failed.tck").string(), (dir_ / "failed.vtp").string());
  if (!last_.empty()) s += fmt::format("; the last good checkpoint is {}", last_.string());
  return s;
}

}  // namespace talus::run
