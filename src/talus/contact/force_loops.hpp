#pragma once
// The loops that apply the contact law to every listed contact and sum the forces and
// torques into the particles.

#include <array>
#include <span>
#include <vector>

#include "talus/geometry/wall.hpp"
#include "talus/neighbor/verlet_list.hpp"
#include "talus/neighbor/wall_candidates.hpp"
#include "talus/state/pair_table.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::contact {

using core::Vec3;

// Below this many particles a loop runs on one thread: starting the team costs more.
inline constexpr std::size_t kParallelMin = 1024;

// Per-pair results, written independently for each pair (so threads never collide) and
// summed per particle in the list's fixed order.
struct PairBuffer {
  std::vector<Vec3> force;     // on i
  std::vector<Vec3> torque_i;  // on i
  std::vector<Vec3> torque_j;  // on j
  void resize(std::size_t n) {
    force.resize(n);
    torque_i.resize(n);
    torque_j.resize(n);
  }
};

struct ContactStats {
  std::size_t contacts = 0;
  double max_overlap_ratio = 0.0;  // deepest overlap / smaller diameter
};

// Forces between particles. xi is the pair history, parallel to the list's pairs; a pair
// that is not touching has its spring reset to zero (the contact opened). `shifts` are the
// periodic image shifts by image code (all zero without periodic axes).
ContactStats pair_forces(state::ParticleStore& p, const neighbor::VerletList& list,
                         const state::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                         double dt, const std::array<Vec3, 27>* shifts = nullptr);

// Forces between particles and walls; xi parallel to the candidates.
ContactStats wall_forces(state::ParticleStore& p, const neighbor::WallCandidates& cand,
                         const std::vector<geometry::Wall>& walls, const state::PairTable& table,
                         std::span<Vec3> xi, double dt);

}  // namespace talus::contact
