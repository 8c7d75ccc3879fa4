#pragma once
// VTK snapshots for ParaView: one PolyData file (.vtp) per snapshot, its particles in id order
// (whatever re-orders the slots or splits the run), with radius, velocity,
// angular velocity, species, id and fixed (1 for a glued bead) as point data, and a .pvd index that
// lists them with their times (open particles.pvd in ParaView; a Glyph filter scaled by radius
// draws the spheres). The walls go into walls.pvd: their triangles at every snapshot while one
// of them moves (a drum turning), else once (and again when a gate is removed).

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "talus/engine/observer.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::output {

// How the data arrays are written: VTK's inline binary (base64, the default: a third of the
// text's size, and every bit of the doubles) or text, for reading by eye.
enum class VtkFormat { kBinary, kAscii };

// The .vtp file of one snapshot of the simulation's particles. A split run's ranks make it
// together (every rank at the same step): rank 0 gets every rank's particles in id order, the
// others an empty string.
std::string particles_vtp(const engine::Simulation& sim, VtkFormat format = VtkFormat::kBinary);
// The .vtp file of its active walls where they are now, as triangles with each one's wall
// number (cell data "wall"): all but a chute's own surface (chute.vtp). Every rank of a split
// run at the same step (the planes are drawn over the particles' span on every rank).
std::string walls_vtp(const engine::Simulation& sim, VtkFormat format = VtkFormat::kBinary);

class VtkWriter : public engine::Observer {
 public:
  // A snapshot every `every` steps (and of the final state), into dir/vtk/.
  VtkWriter(std::filesystem::path dir, std::int64_t every, VtkFormat format = VtkFormat::kBinary);
  std::string name() const override { return "vtk"; }
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

 private:
  void write_snapshot(const engine::Simulation& sim);
  void write_index() const;
  std::filesystem::path dir_;
  VtkFormat format_;
  std::vector<std::pair<double, std::string>> snapshots_;
  // walls.pvd's: a file at every snapshot while a wall moves, else when the walls change.
  std::vector<std::pair<double, std::string>> wall_snapshots_;
  std::vector<char> walls_drawn_;  // which walls were active in the last walls file
};

}  // namespace talus::output
