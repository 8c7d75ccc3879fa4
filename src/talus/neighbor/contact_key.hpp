#pragma once
// The keys that name a contact across neighbour rebuilds, re-orderings and removals: stable
// particle ids (and a wall's primitive), never array slots. The lists make them; the
// contact history is stored and found by them.

#include <algorithm>
#include <cstdint>

namespace talus::neighbor {

inline std::uint64_t pair_key(std::uint32_t id_a, std::uint32_t id_b) {
  const std::uint32_t lo = std::min(id_a, id_b), hi = std::max(id_a, id_b);
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}
// +1 when the list's (a, b) order is the stored (low id, high id) orientation.
inline double pair_orientation(std::uint32_t id_a, std::uint32_t id_b) {
  return id_a < id_b ? 1.0 : -1.0;
}
// A wall contact's surface: its primitive numbered across all the walls of a simulation, the
// primitives of wall 0 first, then those of wall 1, ... (WallCandidates::first_primitive),
// so that 32 bits name any facet of any mesh.
inline std::uint64_t wall_key(std::uint32_t surface, std::uint32_t particle_id) {
  return (static_cast<std::uint64_t>(surface) << 32) | particle_id;
}

}  // namespace talus::neighbor
