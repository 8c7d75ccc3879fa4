#pragma once
// Velocity Verlet for translation and rotation (PHYSICS.md section 2): a half kick with the
// old forces, a drift, new forces, and a second half kick. Spheres only, so the angular
// velocity is kicked with the scalar inverse inertia 1 / (2/5 m R^2).
//
// The second half kicks wait for the next step's first, in the same pass (the forces and
// torques do not change between the two): between steps the stored v and w are half a kick
// behind, and velocity_at_step and spin_at_step give them at the step. Nothing in a step reads
// v or w before that pass, so the forces are those of the plain scheme, bit for bit, and a
// step makes one pass over the particles instead of two. The state is checked in that pass
// too: the positions it makes, the velocities it drifts with and the forces it kicks with
// (those the step before found).

#include <cstdint>
#include <limits>

#include "talus/core/parallel.hpp"
#include "talus/core/vec3_quads.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::integrate {

// One half kick of a value at its rate of change, `h_inverse` being half the step times the
// inverse mass or inertia: the one expression every kick, quads lane by lane included, makes.
inline core::Vec3 kicked(const core::Vec3& value, const core::Vec3& rate, double h_inverse) {
  return value + rate * h_inverse;
}

// The arrays a half kick reads and writes, read through local pointers (so that the compiler
// need not reload them after each store), and the kick of one particle.
struct HalfKick {
  HalfKick(state::ParticleStore& p, double dt)
      : v(p.v.data()),
        w(p.w.data()),
        f(p.f.data()),
        t(p.t.data()),
        inv_mass(p.inv_mass.data()),
        inv_inertia(p.inv_inertia.data()),
        h(0.5 * dt) {}
  void velocity(std::size_t i) const { v[i] = kicked(v[i], f[i], h * inv_mass[i]); }
  void spin(std::size_t i) const { w[i] = kicked(w[i], t[i], h * inv_inertia[i]); }
  core::Vec3* v;
  core::Vec3* w;
  const core::Vec3* f;
  const core::Vec3* t;
  const double* inv_mass;
  const double* inv_inertia;
  double h;
};

// Where the particles may be: within [lo, hi] along each axis (infinite bounds along an axis
// that is not checked, and by default).
struct Bounds {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  core::Vec3 lo{-kInf, -kInf, -kInf}, hi{kInf, kInf, kInf};
};

// What a check of the state found: counts that are zero when every particle is good, one of
// lanes with a non-finite position, velocity or force, and one of position components outside
// the bounds. (Lanes, not particles: the check runs four particles at a time as quads, whose
// lanes mix their components.)
struct BadState {
  std::uint64_t non_finite = 0, outside = 0;
  void join(const BadState& o) {
    non_finite += o.non_finite;
    outside += o.outside;
  }
};

// The check of particles [first, last): on a team of threads when there are many.
BadState count_bad_state(const state::ParticleStore& p, const Bounds& b, std::size_t first,
                         std::size_t last);

// The second half kicks of the velocities and angular velocities, for a state left behind
// (kick_drift's `behind`) that is to be at the step.
// Particles [0, count) only: a rank's own, not its ghosts (engine/domain.hpp).
void half_kick(state::ParticleStore& p, double dt, std::size_t count = SIZE_MAX);

// What a kick and drift found: the figures of the velocities drifted with (core::Spread): the
// largest |v - centre|^2 for the `centre` given to kick_drift (a NaN for a NaN velocity), and
// their bounding box; and the check of the state it made (the new positions, the velocities
// drifted with, the forces kicked with).
struct Drift {
  core::Spread figures;
  BadState bad;
};

// The first half kick and the drift in one pass (each particle's state is read and written
// once, not twice): the same arithmetic as a half kick and then a drift; with `behind` (the
// last step's second half kicks not yet made) the velocities and angular velocities get both
// half kicks, one after the other. No particle moved further than sqrt(spread2) dt from where
// a particle at the velocity `centre` would have gone, and so none further than
// (sqrt(spread2) + |centre|) dt from where it was.
// Particles [0, count) only, as half_kick.
Drift kick_drift(state::ParticleStore& p, double dt, core::Vec3 centre = {}, bool behind = false,
                 const Bounds& bounds = {}, std::size_t count = SIZE_MAX);

// Particle i's velocity and angular velocity at the step, from the stored ones half a kick
// behind: the same bits as the second half kick would have left.
core::Vec3 velocity_at_step(const state::ParticleStore& p, double dt, std::size_t i);
core::Vec3 spin_at_step(const state::ParticleStore& p, double dt, std::size_t i);

}  // namespace talus::integrate
