#pragma once
// Outlets ([[outlets]] in a case file): a box, a cylinder, or the far side of a plane, where
// beads are taken out of the simulation. Each bead removed is recorded (time, id, species,
// mass, diameter, position and velocity as it was taken), so that discharge rates per species
// come from the records: the beads are accounted for, not lost.

#include <cstdint>
#include <string>
#include <vector>

#include "talus/core/vec3.hpp"
#include "talus/engine/updater.hpp"
#include "talus/insert/shape.hpp"

namespace talus::insert {

struct OutletSpec {
  std::string name;
  bool plane = false;  // the far side of the plane through `point` with `normal`, else `shape`
  Shape shape;
  core::Vec3 point, normal;

  // Whether a bead centred at x is taken out.
  bool takes(const core::Vec3& x) const {
    return plane ? core::dot(x - point, normal) > 0.0 : shape.holds(x, 0.0);
  }
};

struct OutletRecord {
  double time = 0.0;  // s
  std::uint32_t id = 0;
  std::uint16_t species = 0;
  double mass = 0.0;      // kg
  double diameter = 0.0;  // m
  core::Vec3 position;    // m
  core::Vec3 velocity;    // m/s
};

class Outlet : public engine::Updater {
 public:
  explicit Outlet(OutletSpec spec) : spec_(std::move(spec)) {}
  // Takes out every moving bead whose centre is in the outlet, after each step.
  void update(engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;
  // A split run's records, every rank's, on every rank, in time order (each rank takes out its
  // own beads): before a checkpoint and at the end. Every rank must call it at the same step.
  void gather(const engine::Simulation& sim);

  const OutletSpec& spec() const { return spec_; }
  const std::vector<OutletRecord>& records() const { return records_; }

 private:
  OutletSpec spec_;
  std::vector<OutletRecord> records_;
  std::vector<char> flag_;
};

// The steady discharge rate of a series of records (in time order) with the given mass: the
// least-squares slope of the cumulative mass over time between 20 % and 80 % of the total, kg/s
// (the start-up and the last beads of an emptying silo left out); 0 with fewer than 10 records.
double steady_rate(const std::vector<double>& time, const std::vector<double>& mass);

}  // namespace talus::insert
