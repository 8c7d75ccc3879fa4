#pragma once
// Particle-wall candidate contacts: every (particle, wall) with the sphere's surface within
// the skin of the wall, found at each neighbour rebuild. Removed walls are left out.

#include <cstdint>
#include <span>
#include <vector>

#include "talus/geometry/wall.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::neighbor {

struct WallCandidates {
  std::vector<std::uint32_t> particle;  // slot
  std::vector<std::uint16_t> wall;      // index into the wall list
  std::vector<std::uint64_t> key;       // contact-history key

  std::size_t size() const { return particle.size(); }
  void build(const state::ParticleStore& p, const std::vector<geometry::Wall>& walls,
             const std::vector<char>& wall_active, double skin);
  // For particles removed (as VerletList::remove_particles): drops their candidates and
  // renumbers the rest; `kept` gets each remaining candidate's index before.
  void remove_particles(std::span<const std::uint32_t> slot_after,
                        std::vector<std::uint32_t>& kept);
};

}  // namespace talus::neighbor
