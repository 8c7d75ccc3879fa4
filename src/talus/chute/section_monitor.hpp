#pragma once
// A section monitor ("a small section halfway down the chute", PHYSICS.md section 5): the
// slab s0 +- w/2 across the whole cross-section. Every sampling interval after the release
// it records, per species, the particle count and the mean and standard deviation of the
// velocity along s, t and n, and the small-particle volume fraction phi of the slab. By the
// chute's symmetry the mean transverse velocity is zero but for noise; its spread is what
// tells a calm flow from an agitated one. With them, the flow's regime in the slab: its depth
// (the 90th percentile of the grain tops above the section's lowest point, as the layer bins
// read it), its packing (the solid volume over the slab's volume of the section below that
// depth), its mean speed along s (by mass), and phi in each third of that depth. On a periodic
// chute the slab may span the whole period: positions are taken into it first.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/engine/observer.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/measure/small_rule.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::chute {

struct MonitorSample {
  double time = 0.0;                      // s since release
  std::vector<std::size_t> count;         // per species
  std::vector<core::Vec3> mean_velocity;  // per species (s, t, n); no data (NaN) when none
  std::vector<core::Vec3> velocity_sd;    // per species, the standard deviation of each
  double phi = 0.0;                       // no data (NaN) for an empty slab
  double depth = 0.0;                     // m; these three no data for an empty slab
  double packing = 0.0;
  double speed = 0.0;     // m/s, along s
  double diameter = 0.0;  // m, the mean of the slab's beads
  // The flow split in thirds of its depth by the height of each bead's centre (1 the bottom,
  // as the paper's bins): the small species' share phi and the solid volume of each third.
  std::array<double, 3> layer_phi{};
  std::array<double, 3> layer_volume{};
};

class SectionMonitor : public engine::Observer {
 public:
  // Monitor `index` of the case (its name is monitor-<index>).
  SectionMonitor(const geometry::Chute& chute, chute::MonitorSpec spec, std::size_t species_count,
                 const measure::SmallRule& small, std::string name)
      : Observer(engine::Trigger::interval(spec.interval)),
        chute_(chute),
        spec_(spec),
        species_(species_count),
        small_(small),
        name_(std::move(name)) {}
  std::string name() const override { return name_; }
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
  geometry::Chute chute_;
  chute::MonitorSpec spec_;
  std::size_t species_;
  measure::SmallRule small_;
  std::string name_;
  double release_ = 0.0;
  std::vector<MonitorSample> samples_;
  std::vector<double> tops_;  // of the slab's grains, m above the section's lowest point
  struct Grain {
    double height, volume;
    bool small;
  };
  std::vector<Grain> grains_;  // the slab's, for the split in layers
  // A sample at `time` of the beads of `p` in the slab, velocity(i) the velocity of bead i.
  template <class InSlab, class Velocity>
  void sample(const state::ParticleStore& p, double time, InSlab&& in_slab, Velocity&& velocity);
  void regime(MonitorSample& m, double volume, double mass, double momentum, double diameters);
};

}  // namespace talus::chute
