#include "talus/measure/section_monitor.hpp"

#include "talus/core/constants.hpp"
#include "talus/measure/segregation.hpp"
#include "talus/sim/simulation.hpp"

namespace talus::measure {

void SectionMonitor::observe(const sim::Simulation& sim) {
  // Sample at the first step at or after each multiple of the interval.
  if (!active_ || sim.time() < next_ - 0.5 * sim.settings().time_step) return;
  next_ += spec_.interval;
  const auto& p = sim.particles();
  MonitorSample m;
  m.time = sim.time() - release_;
  m.count.assign(species_, 0);
  m.mean_velocity.assign(species_, {});
  double small = 0.0, all = 0.0;
  const double lo = spec_.position - 0.5 * spec_.thickness,
               hi = spec_.position + 0.5 * spec_.thickness;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i) || p.x[i].x < lo || p.x[i].x >= hi) continue;
    ++m.count[p.species[i]];
    m.mean_velocity[p.species[i]] += p.v[i];
    const double v = core::sphere_volume(p.radius[i]);
    all += v;
    if (p.species[i] == small_) small += v;
  }
  for (std::size_t k = 0; k < species_; ++k) {
    if (m.count[k] > 0) m.mean_velocity[k] = m.mean_velocity[k] / static_cast<double>(m.count[k]);
  }
  m.phi = small_fraction(small, all);
  samples_.push_back(std::move(m));
}

}  // namespace talus::measure
