#include "talus/sim/simulation.hpp"

#include <algorithm>

#include "talus/integrate/velocity_verlet.hpp"

namespace talus::sim {

Simulation::Simulation(state::PairTable table, std::vector<geometry::Wall> walls, Settings settings)
    : table_(std::move(table)),
      walls_(std::move(walls)),
      wall_active_(walls_.size(), 1),
      settings_(settings) {}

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

  list_.build(particles_, settings_.skin);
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
    pair = contact::pair_forces(particles_, list_, table_, pair_xi_, pair_buffer_, spring_dt);
  }
  {
    ScopedPhase timer(times_, Phase::kWallForces);
    wall = contact::wall_forces(particles_, wall_cand_, walls_, table_, wall_xi_, spring_dt);
  }
  contacts_ = pair.contacts + wall.contacts;
  max_overlap_ratio_ =
      std::max({max_overlap_ratio_, pair.max_overlap_ratio, wall.max_overlap_ratio});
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
