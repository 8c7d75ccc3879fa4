#pragma once
// VTK snapshots for ParaView: one PolyData file (.vtp) per snapshot, with radius, velocity,
// angular velocity, species and id as point data, and a .pvd index that lists them with their
// times (open particles.pvd in ParaView; a Glyph filter scaled by radius draws the spheres).

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "talus/sim/observer.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::io {

// The .vtp text of one snapshot of the simulation's particles.
std::string particles_vtp(const sim::Simulation& sim);

class VtkWriter : public sim::Observer {
 public:
  VtkWriter(std::filesystem::path dir, std::int64_t every);
  void observe(const sim::Simulation& sim) override;
  void finish(const sim::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

 private:
  void write_snapshot(const sim::Simulation& sim);
  void write_index() const;
  std::filesystem::path dir_;
  std::uint64_t every_;
  std::vector<std::pair<double, std::string>> snapshots_;
};

}  // namespace talus::io
