#pragma once
// Particle-wall candidate contacts: every (particle, wall, primitive) with the sphere's surface
// within the skin of the primitive (the whole surface of an analytic wall, a facet of a mesh).
// Removed walls are left out. The walls stay where they are, so the candidates hold while every
// particle is within `reach` of where it was when they were found (absolute displacement, unlike
// the pair list, which follows the flow): they are found again at each rebuild of the pair list,
// and on their own in between when some particle has moved that far.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "talus/geometry/wall.hpp"
#include "talus/neighbor/verlet_list.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::neighbor {

// In wall order (all the candidates of wall 0, then those of wall 1, ...; within a wall by
// particle slot, then primitive): the wall loop finds each wall's run by bisection.
struct WallCandidates {
  std::vector<std::uint32_t> particle;   // slot
  std::vector<std::uint16_t> wall;       // index into the wall list
  std::vector<std::uint32_t> primitive;  // of its wall
  std::vector<std::uint64_t> key;        // contact-history key (neighbor::wall_key)
  std::vector<state::Vec3> at_build;     // per particle slot: where it was when they were found
  DriftBound drift;                      // since then
  std::size_t builds = 0;
  // How far a particle may move from where it was at the build before the candidates must be
  // found again. Only the particle moves, not the wall: a sphere found farther than the skin
  // from every wall cannot touch one before it has moved the skin, where its distance to each
  // is exact (geometry::DistanceBound); a hair less for the rounding. Half the skin where
  // some wall's distance is not (a curved chute base's is within O(d^2 / R_c) of it).
  double reach = 0.0;

  // When they were found: a moving wall's candidates are found where it was then.
  double time = 0.0;
  // Per wall: the farthest a particle was from a rotating wall's pivot at the build, plus
  // `reach` (how far its turn can move a sphere's body-frame position: Motion::moved_between).
  std::vector<double> pivot_radius;

  // Whether some particle of [0, count) may have moved `reach` relative to some wall since the
  // candidates were found: the particles' own moves, and the walls' since then.
  bool needs_rebuild(const state::ParticleStore& p, std::size_t count,
                     const std::vector<geometry::Wall>& walls, const std::vector<char>& wall_active,
                     double t) const {
    if (count != at_build.size() || pivot_radius.size() != walls.size()) return true;
    double walls_moved = 0.0;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (wall_active[w] && walls[w].motion.moves())
        walls_moved =
            std::max(walls_moved, walls[w].motion.moved_between(time, t, pivot_radius[w]));
    }
    if (walls_moved >= 0.5 * reach) return true;
    const double left = reach - walls_moved;
    return !drift.surely_within(left) && moved_beyond(std::span(p.x).first(count), at_build, left);
  }

  std::size_t size() const { return particle.size(); }
  // Where each wall's primitives start in the numbering across all walls that the keys use;
  // throws std::invalid_argument when they are more than 32 bits can number.
  static std::vector<std::uint32_t> first_primitive(const std::vector<geometry::Wall>& walls);
  // The candidates of particles [0, count) at time t (where the moving walls are then): a
  // split run's own particles, whose owner alone computes their wall forces
  // (engine/domain.hpp).
  void build(const state::ParticleStore& p, std::size_t count,
             const std::vector<geometry::Wall>& walls, const std::vector<char>& wall_active,
             double skin, double t);
  // For particles removed (as VerletList::remove_particles): drops their candidates and
  // renumbers the rest; `kept` gets each remaining candidate's index before.
  void remove_particles(std::span<const std::uint32_t> slot_after,
                        std::vector<std::uint32_t>& kept);
};

}  // namespace talus::neighbor
