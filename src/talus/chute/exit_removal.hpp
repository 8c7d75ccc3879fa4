#pragma once
// Removal at the exit: a particle whose centre crosses the exit plane s = L is recorded there
// (time, species, position and velocity, interpolated to the plane) and removed once clear
// of the lip, so that the cost follows the particles still in the chute. A particle that
// bounces over the rim is removed and counted as escaped, reported, never hidden; one found
// through a wall or behind the upper end has tunnelled, and stops the run (SimulationError).

#include <cstdint>
#include <vector>

#include "talus/engine/updater.hpp"
#include "talus/geometry/chute.hpp"

namespace talus::chute {

struct ExitRecord {
  double time = 0.0;  // s since release
  std::uint32_t id = 0;
  std::uint16_t species = 0;
  double mass = 0.0;
  double radius = 0.0;
  core::Vec3 position;  // chute frame, on the exit plane
  core::Vec3 velocity;
  double height = 0.0;  // of the centre above the local wall, m
};

struct Escape {
  double time = 0.0;  // s since release (negative while settling)
  std::uint32_t id = 0;
  core::Vec3 position;
  geometry::Place place = geometry::Place::kThroughWall;
};

class ExitRemoval : public engine::Updater {
 public:
  explicit ExitRemoval(const geometry::Chute& chute) : chute_(chute) {}
  void set_release_time(double t) { release_time_ = t; }
  void update(engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  // A split run's records, escapes and pending beads, every rank's, on every rank
  // (engine/domain.hpp: each rank removes its own beads), in time order; this rank's in one
  // that is not split. Every rank must ask at the same step.
  struct Gathered {
    std::vector<ExitRecord> records;
    std::vector<Escape> escapes;
    std::vector<std::uint32_t> recorded_ids;
  };
  Gathered gathered(const engine::Simulation& sim) const;
  // save() of the gathered state, for a split run's checkpoint (rank 0's is the one kept): a
  // run on any number of ranks restores it (each rank prunes the pending beads it does not
  // own at its next update).
  void save_gathered(core::ArchiveWriter& out, const engine::Simulation& sim) const;

  const std::vector<ExitRecord>& records() const { return records_; }
  const std::vector<Escape>& escapes() const { return escapes_; }
  // Particles past the exit, recorded, still in the simulation (clearing the lip); a split
  // run's rank's own.
  std::size_t pending() const { return recorded_ids_.size(); }

 private:
  const geometry::Chute& chute_;
  double release_time_ = 0.0;
  std::vector<ExitRecord> records_;
  std::vector<Escape> escapes_;
  std::vector<std::uint32_t> recorded_ids_;  // past the exit, recorded, not yet removed
  std::vector<char> flag_;
  std::vector<std::uint32_t> past_exit_;  // scratch: the ids of the watched beads past it
  // The beads to classify until the wall candidates are next found: those that may have left
  // the inside since, which between builds every bead has moved less than the candidates'
  // reach (neighbor::WallCandidates).
  std::vector<std::uint32_t> watched_;
  std::size_t watched_at_build_ = kNoBuild;
  static constexpr std::size_t kNoBuild = ~std::size_t{0};
  void choose_watched(const engine::Simulation& sim);
};

}  // namespace talus::chute
