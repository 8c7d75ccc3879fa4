#pragma once
// trajectory.csv: the history of chosen particles, for verification and plotting.
// Header: time,id,x,y,z,vx,vy,vz,wx,wy,wz (SI units). The time is the simulation's: a chute
// run's counts from the start of its settling (its release is summary.json's fill.settle_time).

#include <cstdint>
#include <filesystem>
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
  mutable io::AtomicFile file_;  // save() flushes it
  std::optional<std::vector<std::uint32_t>> ids_;
  state::SlotIndex slots_;          // scratch, per frame
  std::vector<std::uint32_t> all_;  // scratch: every slot, in the order of the ids
};

}  // namespace talus::output
