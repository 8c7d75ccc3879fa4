#pragma once
// trajectory.csv: the history of chosen particles, for verification and plotting.
// Header: time,id,x,y,z,vx,vy,vz,wx,wy,wz (SI units). The time is the simulation's: a chute
// run's counts from the start of its settling (its release is summary.json's fill.settle_time).
// A split run gathers the chosen particles at rank 0 for each frame, which writes the file.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "talus/engine/observer.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::output {

class TrajectoryWriter : public engine::Observer {
 public:
  // The particles of `ids`, or every particle (nullopt), each frame in the order of their ids.
  TrajectoryWriter(const std::filesystem::path& file, std::optional<std::vector<std::uint32_t>> ids,
                   std::int64_t every, bool resuming = false);
  std::string name() const override { return "trajectory"; }
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

 private:
  // The file, opened at the first frame by the process that writes it (nullptr elsewhere).
  io::AtomicFile* file(const engine::Simulation& sim);
  template <class Velocity, class Spin>
  void write_frame(io::AtomicFile& f, double time, const state::ParticleStore& p,
                   Velocity&& velocity, Spin&& spin);
  std::filesystem::path path_;
  bool resuming_;
  std::uint64_t resume_at_ = 0;                   // the length a checkpoint kept, when resuming
  mutable std::unique_ptr<io::AtomicFile> file_;  // save() flushes it
  std::optional<std::vector<std::uint32_t>> ids_;
  std::vector<std::uint32_t> sorted_ids_;  // of ids_, to choose a split run's
  state::SlotIndex slots_;                 // scratch, per frame
};

}  // namespace talus::output
