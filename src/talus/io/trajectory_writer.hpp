#pragma once
// trajectory.csv: the history of chosen particles, for verification and plotting.
// Header: time,id,x,y,z,vx,vy,vz,wx,wy,wz (SI units).

#include <cstdint>
#include <filesystem>
#include <vector>

#include "talus/io/atomic_file.hpp"
#include "talus/sim/observer.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::io {

class TrajectoryWriter : public sim::Observer {
 public:
  TrajectoryWriter(const std::filesystem::path& file, std::vector<std::uint32_t> ids,
                   std::int64_t every, bool resuming = false);
  void observe(const sim::Simulation& sim) override;
  void finish(const sim::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

 private:
  mutable AtomicFile file_;  // save() flushes it
  std::vector<std::uint32_t> ids_;
  state::SlotIndex slots_;  // scratch, per frame
  std::uint64_t every_;
};

}  // namespace talus::io
