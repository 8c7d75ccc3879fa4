#include "talus/neighbor/wall_candidates.hpp"

#include "talus/neighbor/contact_key.hpp"

namespace talus::neighbor {

void WallCandidates::build(const state::ParticleStore& p, const std::vector<geometry::Wall>& walls,
                           const std::vector<char>& wall_active, double skin) {
  particle.clear();
  wall.clear();
  key.clear();
  at_build = p.x;
  drift.reset();
  ++builds;
  bool exact = true;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (wall_active[w] &&
        geometry::distance_bound(walls[w].shape).kind == geometry::DistanceBound::Kind::kNone)
      exact = false;
  }
  reach = exact ? (1.0 - 1e-6) * skin : 0.5 * skin;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!wall_active[w]) continue;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.is_fixed(i)) continue;
      const geometry::SurfacePoint sp = geometry::nearest(walls[w].shape, p.x[i]);
      if (sp.distance < p.radius[i] + skin) {
        particle.push_back(static_cast<std::uint32_t>(i));
        wall.push_back(static_cast<std::uint16_t>(w));
        key.push_back(wall_key(static_cast<std::uint32_t>(w), sp.primitive, p.id[i]));
      }
    }
  }
}

void WallCandidates::remove_particles(std::span<const std::uint32_t> slot_after,
                                      std::vector<std::uint32_t>& kept) {
  kept.clear();
  std::size_t out = 0;
  for (std::size_t e = 0; e < particle.size(); ++e) {
    const std::uint32_t i = slot_after[particle[e]];
    if (i == state::ParticleStore::kRemoved) continue;
    particle[out] = i;
    wall[out] = wall[e];
    key[out] = key[e];
    kept.push_back(static_cast<std::uint32_t>(e));
    ++out;
  }
  particle.resize(out);
  wall.resize(out);
  key.resize(out);
  state::ParticleStore::keep_slots(at_build, slot_after);
}

}  // namespace talus::neighbor
