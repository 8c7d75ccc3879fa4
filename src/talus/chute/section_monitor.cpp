#include "talus/chute/section_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/measure/segregation.hpp"
#include "talus/neighbor/periodic_box.hpp"

namespace talus::chute {

void SectionMonitor::observe(const engine::Simulation& sim) {
  const double lo = spec_.position - 0.5 * spec_.thickness,
               hi = spec_.position + 0.5 * spec_.thickness;
  const double period = chute_.spec().periodic ? chute_.spec().length : 0.0;
  const auto in_slab = [&](const state::ParticleStore& p, std::size_t i) {
    const double s = neighbor::wrap_into(p.x[i].x, 0.0, period);
    return !p.is_fixed(i) && s >= lo && s < hi;
  };
  if (!sim.domain()) {
    sample(sim.particles(), sim.time(), in_slab, [&](std::size_t i) { return sim.velocity(i); });
    return;
  }
  // A split run's slab, every rank's beads in it, on every rank.
  const state::ParticleStore slab = sim.gather_particles(in_slab);
  sample(slab, sim.time(), in_slab, [&](std::size_t i) { return slab.v[i]; });
}

template <class InSlab, class Velocity>
void SectionMonitor::sample(const state::ParticleStore& p, double time, InSlab&& in_slab,
                            Velocity&& velocity) {
  MonitorSample m;
  m.time = time - release_;
  m.count.assign(species_, 0);
  m.mean_velocity.assign(species_, {});
  std::vector<core::Vec3> square(species_);
  double small = 0.0, all = 0.0, mass = 0.0, momentum = 0.0, diameters = 0.0;
  tops_.clear();
  grains_.clear();
  const double period = chute_.spec().periodic ? chute_.spec().length : 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!in_slab(p, i)) continue;
    const double s = neighbor::wrap_into(p.x[i].x, 0.0, period);
    ++m.count[p.species[i]];
    const core::Vec3 u = velocity(i);
    m.mean_velocity[p.species[i]] += u;
    square[p.species[i]] += core::Vec3{u.x * u.x, u.y * u.y, u.z * u.z};
    const double v = core::sphere_volume(p.radius[i]);
    all += v;
    const bool is_small = small_(p.species[i], 2.0 * p.radius[i]);
    if (is_small) small += v;
    mass += p.mass[i];
    momentum += p.mass[i] * u.x;
    diameters += 2.0 * p.radius[i];
    const double n = p.x[i].z - chute_.spec().base->elevation(s);
    tops_.push_back(n + p.radius[i]);
    grains_.push_back({n, v, is_small});
  }
  regime(m, all, mass, momentum, diameters);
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

// Depth, packing, speed and mean diameter of a sample from the slab's sums and grain tops.
void SectionMonitor::regime(MonitorSample& m, double volume, double mass, double momentum,
                            double diameters) {
  if (tops_.empty()) {
    m.depth = m.packing = m.speed = m.diameter = measure::kNoData;
    m.layer_phi.fill(measure::kNoData);
    return;
  }
  const std::size_t k = (tops_.size() - 1) * 9 / 10;
  std::nth_element(tops_.begin(), tops_.begin() + static_cast<std::ptrdiff_t>(k), tops_.end());
  m.depth = tops_[k];
  const double bulk = spec_.thickness * chute_.spec().section->area_below(m.depth);
  m.packing = bulk > 0.0 ? volume / bulk : measure::kNoData;
  m.speed = momentum / mass;
  m.diameter = diameters / static_cast<double>(tops_.size());
  std::array<double, 3> small{};
  for (const Grain& g : grains_) {
    // Clamped before the conversion: a bead flung far above the flow stays in the top third.
    const auto l = static_cast<std::size_t>(
        m.depth > 0.0 ? std::clamp(std::floor(3.0 * g.height / m.depth), 0.0, 2.0) : 0.0);
    m.layer_volume[l] += g.volume;
    if (g.small) small[l] += g.volume;
  }
  for (std::size_t l = 0; l < 3; ++l)
    m.layer_phi[l] = measure::small_fraction(small[l], m.layer_volume[l]);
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
    out.put(m.depth);
    out.put(m.packing);
    out.put(m.speed);
    out.put(m.diameter);
    out.put(m.layer_phi);
    out.put(m.layer_volume);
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
    in.get(m.depth);
    in.get(m.packing);
    in.get(m.speed);
    in.get(m.diameter);
    in.get(m.layer_phi);
    in.get(m.layer_volume);
    if (m.count.size() != species_ || m.mean_velocity.size() != species_ ||
        m.velocity_sd.size() != species_)
      throw core::ArchiveError("monitor saved for a different number of species");
    samples_.push_back(std::move(m));
  }
}

}  // namespace talus::chute
