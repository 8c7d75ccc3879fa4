#pragma once
// Velocity Verlet for translation and rotation (PHYSICS.md section 2): a half kick with the
// old forces, a drift, new forces, and a second half kick. Spheres only, so the angular
// velocity is kicked with the scalar inverse inertia 1 / (2/5 m R^2).

#include "talus/core/parallel.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::integrate {

inline void half_kick(state::ParticleStore& p, double dt) {
  const double h = 0.5 * dt;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (core::worth_a_team(n, 1024))
  for (std::size_t i = 0; i < n; ++i) {
    p.v[i] += p.f[i] * (h * p.inv_mass[i]);
    p.w[i] += p.t[i] * (h * p.inv_inertia[i]);
  }
}

inline void drift(state::ParticleStore& p, double dt) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) if (core::worth_a_team(n, 1024))
  for (std::size_t i = 0; i < n; ++i) p.x[i] += p.v[i] * dt;
}

}  // namespace talus::integrate
