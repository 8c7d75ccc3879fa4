#pragma once
// A section monitor ("a small section halfway down the chute", PHYSICS.md section 5): the
// slab s0 +- w/2 across the whole cross-section. Every sampling interval after the release
// it records, per species, the particle count and the mean and standard deviation of the
// velocity along s, t and n, and the small-particle volume fraction phi of the slab. By the
// chute's symmetry the mean transverse velocity is zero but for noise; its spread is what
// tells a calm flow from an agitated one.

#include <cstdint>
#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/engine/observer.hpp"

namespace talus::chute {

struct MonitorSample {
  double time = 0.0;                      // s since release
  std::vector<std::size_t> count;         // per species
  std::vector<core::Vec3> mean_velocity;  // per species (s, t, n); no data (NaN) when none
  std::vector<core::Vec3> velocity_sd;    // per species, the standard deviation of each
  double phi = 0.0;                       // no data (NaN) for an empty slab
};

class SectionMonitor : public engine::Observer {
 public:
  // Monitor `index` of the case (its name is monitor-<index>).
  SectionMonitor(chute::MonitorSpec spec, std::size_t species_count, std::size_t small_species,
                 std::size_t index = 0)
      : Observer(engine::Trigger::interval(spec.interval)),
        spec_(spec),
        species_(species_count),
        small_(small_species),
        index_(index) {}
  std::string name() const override { return "monitor-" + std::to_string(index_); }
  // Samples from the release on, at the first step at or after each multiple of the interval.
  void set_release_time(double t) {
    release_ = t;
    trigger().start(t);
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
  std::size_t index_;
  double release_ = 0.0;
  std::vector<MonitorSample> samples_;
};

}  // namespace talus::chute
