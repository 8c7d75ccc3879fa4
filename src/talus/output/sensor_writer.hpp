#pragma once
// Flow sensors ([[sensors]] in a case file): planes, or discs of a plane, through which the
// net mass of each species that crossed in the direction of the normal is counted, without
// touching a bead. A crossing is a bead's centre changing sides between two steps within the
// sensor's disc; a jump of more than half a periodic box (a bead wrapped round it) is none.
// sensors.csv gives the cumulative net mass every `interval` seconds; the totals go into
// summary.json.
//
// In a split run each rank looks at its own beads and counts their crossings. A bead that came
// to the rank at a rebuild gets its last look from the rank that had it (hand_over), so that
// a crossing in the step it moved is counted. The tallies are added over the ranks for each
// row, at a checkpoint (gather) and at the end.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "talus/core/vec3.hpp"
#include "talus/engine/observer.hpp"

namespace talus::output {

struct SensorSpec {
  std::string name;
  core::Vec3 point, normal;  // normal: unit, the direction counted positive
  double radius = 0.0;       // of the disc about `point` (0: the whole plane)
};

struct SensorRow {
  double time = 0.0;
  std::vector<double> mass;  // per sensor and species, kg, sensor-major
};

class SensorWriter : public engine::Observer {
 public:
  SensorWriter(std::filesystem::path dir, double interval, std::vector<SensorSpec> sensors,
               std::vector<std::string> species_labels);
  std::string name() const override { return "sensors"; }
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;
  void gather(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  const std::vector<SensorSpec>& sensors() const { return sensors_; }
  const std::vector<std::string>& labels() const { return labels_; }
  // The net mass through each sensor per species so far (sensor-major), kg, and beads; in a
  // split run, over every rank at the last gather or finish.
  std::vector<double> mass() const { return totals().mass; }
  std::vector<std::int64_t> count() const { return totals().count; }
  // Simulated times of the first and last crossing of each sensor (NaN: none).
  std::vector<double> first() const { return totals().first; }
  std::vector<double> last() const { return totals().last; }

 private:
  struct Tally {
    std::vector<double> mass;
    std::vector<std::int64_t> count;
    std::vector<double> first, last;
  };
  Tally none() const;  // no crossing yet
  // Leaves a restored run's tallies to rank 0 (whole_run_).
  void take_share(const engine::Simulation& sim);
  // The whole run's tallies, over every rank (every rank at the same step).
  Tally summed(const engine::Simulation& sim);
  // One process's tallies, or a split run's at the last gather or finish.
  const Tally& totals() const;
  // Looks before for this rank's beads that came from another at the last rebuild.
  void hand_over(const engine::Simulation& sim, std::uint64_t look_before);
  std::filesystem::path dir_;
  double interval_;
  double next_row_ = 0.0;
  std::vector<SensorSpec> sensors_;
  std::vector<std::string> labels_;
  // This rank's tallies (the whole run's when restored: whole_run_), and a split run's over
  // every rank at the last gather or finish.
  Tally mine_, total_;
  bool whole_run_ = false;
  // Each bead's centre at the last look at it, by id (NaN: not seen yet), and that look's
  // number (looks_ counts them).
  std::vector<core::Vec3> seen_;
  std::vector<std::uint64_t> seen_at_;
  std::uint64_t looks_ = 0;
  // A split run's: this rank's beads at the last look, and the lists' builds then.
  std::vector<std::uint32_t> mine_before_;
  std::size_t builds_before_ = static_cast<std::size_t>(-1);
  // Every bead's centre at the last look, from its owner, for a checkpoint (gather).
  std::vector<core::Vec3> seen_all_;
  bool split_ = false;
  std::vector<SensorRow> rows_;
};

}  // namespace talus::output
