#include "talus/sim/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "talus/core/error.hpp"

#include "talus/integrate/velocity_verlet.hpp"

namespace talus::sim {

Simulation::Simulation(state::PairTable table, std::vector<geometry::Wall> walls, Settings settings)
    : table_(std::move(table)),
      walls_(std::move(walls)),
      wall_active_(walls_.size(), 1),
      settings_(settings),
      shifts_(settings.box.shifts()) {}

std::uint32_t Simulation::add_particle(const state::ParticleInit& p) {
  topology_changed_ = true;
  return particles_.add(p, table_.materials()[p.material].density);
}

void Simulation::remove_particles(const std::vector<char>& flag) {
  // Springs are keyed by id, so saving before the removal and rebuilding after it keeps
  // every surviving contact.
  particles_.remove_flagged(flag);
  topology_changed_ = true;
}

void Simulation::deactivate_wall(std::size_t w) {
  if (!wall_active_[w]) return;
  wall_active_[w] = 0;
  topology_changed_ = true;
}

void Simulation::rebuild_neighbors() {
  saved_pairs_.save(pair_keys_, pair_xi_, pair_orientation_);
  saved_walls_.save(wall_cand_.key, wall_xi_, wall_orientation_);

  if (settings_.box.any()) {
    for (Vec3& x : particles_.x) x = settings_.box.wrap(x);
  }
  list_.build(particles_, settings_.skin, settings_.box);
  const std::size_t np = list_.pair_count();
  pair_keys_.resize(np);
  pair_orientation_.resize(np);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    for (std::uint32_t k = list_.first[i]; k < list_.first[i + 1]; ++k) {
      const std::uint32_t a = particles_.id[i], b = particles_.id[list_.second[k]];
      pair_keys_[k] = contact::pair_key(a, b);
      pair_orientation_[k] = contact::pair_orientation(a, b);
    }
  }
  pair_xi_.resize(np);
  saved_pairs_.restore(pair_keys_, pair_orientation_, pair_xi_);

  wall_cand_.build(particles_, walls_, wall_active_, settings_.skin);
  wall_orientation_.assign(wall_cand_.size(), 1.0);
  wall_xi_.resize(wall_cand_.size());
  saved_walls_.restore(wall_cand_.key, wall_orientation_, wall_xi_);
  topology_changed_ = false;
}

void Simulation::compute_forces(double spring_dt) {
  const std::size_t n = particles_.size();
  for (std::size_t i = 0; i < n; ++i) {
    particles_.f[i] = settings_.gravity * particles_.mass[i];
    particles_.t[i] = {};
  }
  contact::ContactStats pair, wall;
  {
    ScopedPhase timer(times_, Phase::kPairForces);
    pair = contact::pair_forces(particles_, list_, table_, pair_xi_, pair_buffer_, spring_dt,
                                settings_.box.any() ? &shifts_ : nullptr);
  }
  {
    ScopedPhase timer(times_, Phase::kWallForces);
    wall = contact::wall_forces(particles_, wall_cand_, walls_, table_, wall_xi_, spring_dt);
  }
  contacts_ = pair.contacts + wall.contacts;
  const double step_overlap = std::max(pair.max_overlap_ratio, wall.max_overlap_ratio);
  max_overlap_ratio_ = std::max(max_overlap_ratio_, step_overlap);
  check_state(step_overlap);
}

void Simulation::check_state(double step_overlap) const {
  const auto& p = particles_;
  const double t = static_cast<double>(step_ + 1) * settings_.time_step;
  auto where = [](const Vec3& x) {
    return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", x.x, x.y, x.z);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    // One sum is finite exactly when all its terms are (barring overflow, also caught).
    const double sum = p.x[i].x + p.x[i].y + p.x[i].z + p.v[i].x + p.v[i].y + p.v[i].z + p.f[i].x +
                       p.f[i].y + p.f[i].z;
    if (!std::isfinite(sum))
      throw core::SimulationError(fmt::format(
          "t = {:.9g} s: particle {} has a non-finite position, velocity or force (at {}, velocity "
          "({:.3g}, {:.3g}, {:.3g}) m/s)",
          t, p.id[i], where(p.x[i]), p.v[i].x, p.v[i].y, p.v[i].z));
  }
  if (step_overlap <= settings_.max_overlap) return;
  // Find the deepest contact to name it.
  double worst = 0.0;
  std::string who;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = list_.first[i]; k < list_.first[i + 1]; ++k) {
      const std::uint32_t j = list_.second[k];
      const double r =
          (p.radius[i] + p.radius[j] - core::norm(p.x[j] + shifts_[list_.image[k]] - p.x[i])) /
          (2.0 * std::min(p.radius[i], p.radius[j]));
      if (r > worst) {
        worst = r;
        who = fmt::format("particles {} and {} at {}", p.id[i], p.id[j], where(p.x[i]));
      }
    }
  }
  for (std::size_t e = 0; e < wall_cand_.size(); ++e) {
    const std::uint32_t i = wall_cand_.particle[e];
    const geometry::Wall& w = walls_[wall_cand_.wall[e]];
    const double r =
        (p.radius[i] - geometry::nearest(w.shape, p.x[i]).distance) / (2.0 * p.radius[i]);
    if (r > worst) {
      worst = r;
      who = fmt::format("particle {} and wall '{}' at {}", p.id[i], w.name, where(p.x[i]));
    }
  }
  throw core::SimulationError(fmt::format(
      "t = {:.9g} s: {} overlap by {:.1f} % of the smaller diameter, beyond the limit "
      "simulation.max_overlap = {}: the contacts are too fast for this material and time step",
      t, who, 100.0 * worst, settings_.max_overlap));
}

void Simulation::prepare() {
  rebuild_neighbors();
  compute_forces(0.0);
  prepared_ = true;
}

void Simulation::step() {
  if (!prepared_) prepare();
  const double dt = settings_.time_step;
  const double t_new = static_cast<double>(step_ + 1) * dt;
  {
    ScopedPhase timer(times_, Phase::kIntegrate);
    integrate::half_kick(particles_, dt);
    integrate::drift(particles_, dt);
  }
  {
    // Updaters: a gate whose time has come is removed.
    ScopedPhase timer(times_, Phase::kUpdaters);
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      if (walls_[w].remove_time <= t_new) deactivate_wall(w);
    }
  }
  {
    ScopedPhase timer(times_, Phase::kNeighbor);
    if (topology_changed_ || list_.needs_rebuild(particles_)) rebuild_neighbors();
  }
  compute_forces(dt);
  {
    ScopedPhase timer(times_, Phase::kIntegrate);
    integrate::half_kick(particles_, dt);
  }
  ++step_;
  time_ = t_new;
}

}  // namespace talus::sim
