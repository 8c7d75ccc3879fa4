#pragma once
// Continuous inflow, the paper's numerical mode (PHYSICS.md section 4): particles enter
// through an inlet slab at a given s at a mass flow rate with given mass fractions, for a
// duration, without overlaps. Every batch interval the mass due is converted to particles;
// the fractional remainder of each species is carried to the next batch, so the mass ratio
// holds exactly over the run. A species of a size distribution draws each bead's size from a
// sampler of its own (insert::SizeSampler) and inserts while half a bead or more is owed.

#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/core/rng.hpp"
#include "talus/engine/updater.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/insert/random_fill.hpp"
#include "talus/insert/size_distribution.hpp"
#include "talus/measure/small_rule.hpp"

namespace talus::chute {

class Inflow : public engine::Updater {
 public:
  Inflow(const geometry::Chute& chute, chute::InflowSpec spec, measure::SmallRule small = {},
         double batch_interval = 0.002);
  void update(engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  bool finished(double time) const { return time >= spec_.duration && backlog_empty(); }
  double inserted_mass() const { return inserted_mass_; }
  std::size_t inserted() const { return inserted_; }
  const std::vector<std::size_t>& inserted_counts() const { return inserted_counts_; }
  // The small beads' share of the volume inserted (by the rule).
  double small_share() const {
    return inserted_volume_ > 0.0 ? small_volume_ / inserted_volume_ : 0.0;
  }

 private:
  bool backlog_empty() const;
  const geometry::Chute& chute_;
  chute::InflowSpec spec_;
  double interval_;
  double next_batch_ = 0.0;
  double last_batch_ = 0.0;
  std::vector<double> owed_;  // kg per species not yet inserted
  core::Rng rng_;
  double inserted_mass_ = 0.0;
  std::size_t inserted_ = 0;
  std::vector<std::size_t> inserted_counts_;  // per species of the mix
  measure::SmallRule small_;
  double inserted_volume_ = 0.0, small_volume_ = 0.0;  // m^3
  // Per species of the mix, used by those of a size distribution (peeked by backlog_empty).
  mutable std::vector<insert::SizeSampler> sizes_;
  // Places one bead of species k and diameter d in the inlet; false when it found no place.
  bool place_one(engine::Simulation& sim, const insert::Region& region, std::size_t k, double d);
};

}  // namespace talus::chute
