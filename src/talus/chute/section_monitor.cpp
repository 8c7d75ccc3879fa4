#include "talus/chute/section_monitor.hpp"

#include <algorithm>
#include <cmath>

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
  std::vector<core::Vec3> square(species_);
  double small = 0.0, all = 0.0;
  const double lo = spec_.position - 0.5 * spec_.thickness,
               hi = spec_.position + 0.5 * spec_.thickness;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i) || p.x[i].x < lo || p.x[i].x >= hi) continue;
    ++m.count[p.species[i]];
    const core::Vec3 u = sim.velocity(i);
    m.mean_velocity[p.species[i]] += u;
    square[p.species[i]] += core::Vec3{u.x * u.x, u.y * u.y, u.z * u.z};
    const double v = core::sphere_volume(p.radius[i]);
    all += v;
    if (p.species[i] == small_) small += v;
  }
  m.velocity_sd.assign(species_, {});
  for (std::size_t k = 0; k < species_; ++k) {
    const double n = static_cast<double>(m.count[k]);
    if (m.count[k] == 0) {
      m.mean_velocity[k] =
          m.velocity_sd[k] = {measure::kNoData, measure::kNoData, measure::kNoData};
      continue;
    }
    const core::Vec3 mean = m.mean_velocity[k] / n, sq = square[k] / n;
    m.mean_velocity[k] = mean;
    for (int a = 0; a < 3; ++a)
      m.velocity_sd[k][a] = std::sqrt(std::max(0.0, sq[a] - mean[a] * mean[a]));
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
    out.put_vector(m.velocity_sd);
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
    in.get_vector(m.velocity_sd);
    in.get(m.phi);
    if (m.count.size() != species_ || m.mean_velocity.size() != species_ ||
        m.velocity_sd.size() != species_)
      throw core::ArchiveError("monitor saved for a different number of species");
    samples_.push_back(std::move(m));
  }
}

}  // namespace talus::chute
