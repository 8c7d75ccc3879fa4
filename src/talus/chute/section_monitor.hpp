#pragma once
// A section monitor ("a small section halfway down the chute", PHYSICS.md section 5): the
// slab s0 +- w/2 across the whole cross-section. Every sampling interval after the release
// it records, per species, the particle count and mean velocity along s, t and n, and the
// small-particle volume fraction phi of the slab.

#include <cstdint>
#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/engine/observer.hpp"

namespace talus::chute {

struct MonitorSample {
  double time = 0.0;                      // s since release
  std::vector<std::size_t> count;         // per species
  std::vector<core::Vec3> mean_velocity;  // per species (s, t, n), zero when none
  double phi = 0.0;
};

class SectionMonitor : public engine::Observer {
 public:
  SectionMonitor(chute::MonitorSpec spec, std::size_t species_count, std::size_t small_species)
      : spec_(spec), species_(species_count), small_(small_species) {}
  void set_release_time(double t) {
    release_ = t;
    next_ = t;
    active_ = true;
  }
  void observe(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  const chute::MonitorSpec& spec() const { return spec_; }
  const std::vector<MonitorSample>& samples() const { return samples_; }

 private:
  chute::MonitorSpec spec_;
  std::size_t species_;
  std::size_t small_;
  double release_ = 0.0;
  double next_ = 0.0;
  bool active_ = false;
  std::vector<MonitorSample> samples_;
};

}  // namespace talus::chute
