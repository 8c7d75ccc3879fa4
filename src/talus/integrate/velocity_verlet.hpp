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
  // Through local pointers, so that the compiler need not reload the arrays after each store.
  core::Vec3* const v = p.v.data();
  core::Vec3* const w = p.w.data();
  const core::Vec3* const f = p.f.data();
  const core::Vec3* const t = p.t.data();
  const double* const inv_mass = p.inv_mass.data();
  const double* const inv_inertia = p.inv_inertia.data();
#pragma omp parallel for schedule(static) if (core::worth_a_team(n, 1024))
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += f[i] * (h * inv_mass[i]);
    w[i] += t[i] * (h * inv_inertia[i]);
  }
}

// The first half kick and the drift in one pass (each particle's state is read and written
// once, not twice): the same arithmetic as half_kick then drift.
inline void kick_drift(state::ParticleStore& p, double dt) {
  const double h = 0.5 * dt;
  const std::size_t n = p.size();
  core::Vec3* const x = p.x.data();
  core::Vec3* const v = p.v.data();
  core::Vec3* const w = p.w.data();
  const core::Vec3* const f = p.f.data();
  const core::Vec3* const t = p.t.data();
  const double* const inv_mass = p.inv_mass.data();
  const double* const inv_inertia = p.inv_inertia.data();
#pragma omp parallel for schedule(static) if (core::worth_a_team(n, 1024))
  for (std::size_t i = 0; i < n; ++i) {
    v[i] += f[i] * (h * inv_mass[i]);
    w[i] += t[i] * (h * inv_inertia[i]);
    x[i] += v[i] * dt;
  }
}

}  // namespace talus::integrate
