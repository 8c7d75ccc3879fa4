#pragma once
// Flow sensors ([[sensors]] in a case file): planes, or discs of a plane, through which the
// net mass of each species that crossed in the direction of the normal is counted, without
// touching a bead. A crossing is a bead's centre changing sides between two steps within the
// sensor's disc; a jump of more than half a periodic box (a bead wrapped round it) is none.
// sensors.csv gives the cumulative net mass every `interval` seconds; the totals go into
// summary.json.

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
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  const std::vector<SensorSpec>& sensors() const { return sensors_; }
  const std::vector<std::string>& labels() const { return labels_; }
  // Net mass through each sensor per species so far (sensor-major), kg, and beads.
  const std::vector<double>& mass() const { return mass_; }
  const std::vector<std::int64_t>& count() const { return count_; }
  // Simulated times of the first and last crossing of each sensor (NaN: none yet).
  const std::vector<double>& first() const { return first_; }
  const std::vector<double>& last() const { return last_; }

 private:
  void add_row(double time);
  std::filesystem::path dir_;
  double interval_;
  double next_row_ = 0.0;
  std::vector<SensorSpec> sensors_;
  std::vector<std::string> labels_;
  std::vector<double> mass_;
  std::vector<std::int64_t> count_;
  std::vector<double> first_, last_;
  // Each bead's centre at the last look, by id (NaN: not seen yet).
  std::vector<core::Vec3> seen_;
  std::vector<SensorRow> rows_;
};

}  // namespace talus::output
