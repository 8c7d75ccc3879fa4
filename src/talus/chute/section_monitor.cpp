#include "talus/chute/section_monitor.hpp"

#include "talus/core/constants.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/measure/segregation.hpp"

namespace talus::chute {

void SectionMonitor::observe(const engine::Simulation& sim) {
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
    m.mean_velocity[p.species[i]] += sim.velocity(i);
    const double v = core::sphere_volume(p.radius[i]);
    all += v;
    if (p.species[i] == small_) small += v;
  }
  for (std::size_t k = 0; k < species_; ++k) {
    if (m.count[k] > 0) m.mean_velocity[k] = m.mean_velocity[k] / static_cast<double>(m.count[k]);
  }
  m.phi = measure::small_fraction(small, all);
  samples_.push_back(std::move(m));
}

void SectionMonitor::save(core::ArchiveWriter& out) const {
  out.section("monitor");
  out.put(release_);
  out.put<std::uint64_t>(samples_.size());
  for (const MonitorSample& m : samples_) {
    out.put(m.time);
    out.put_vector(std::vector<std::uint64_t>(m.count.begin(), m.count.end()));
    out.put_vector(m.mean_velocity);
    out.put(m.phi);
  }
}

void SectionMonitor::restore(core::ArchiveReader& in) {
  in.expect_section("monitor");
  in.get(release_);
  const auto n = in.get<std::uint64_t>();
  samples_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    MonitorSample m;
    in.get(m.time);
    const auto count = in.get_vector<std::uint64_t>();
    m.count.assign(count.begin(), count.end());
    in.get_vector(m.mean_velocity);
    in.get(m.phi);
    if (m.count.size() != species_ || m.mean_velocity.size() != species_)
      throw core::ArchiveError("monitor saved for a different number of species");
    samples_.push_back(std::move(m));
  }
}

}  // namespace talus::chute
