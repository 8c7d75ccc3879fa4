#include "talus/neighbor/wall_candidates.hpp"

#include <limits>
#include <stdexcept>

#include "talus/neighbor/contact_key.hpp"

namespace talus::neighbor {

std::vector<std::uint32_t> WallCandidates::first_primitive(
    const std::vector<geometry::Wall>& walls) {
  std::vector<std::uint32_t> first(walls.size());
  std::uint64_t next = 0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    first[w] = static_cast<std::uint32_t>(next);
    next += geometry::primitive_count(walls[w].shape);
    if (next > std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("the walls have more than 2^32 - 1 primitives in all");
  }
  return first;
}

void WallCandidates::build(const state::ParticleStore& p, std::size_t count,
                           const std::vector<geometry::Wall>& walls,
                           const std::vector<char>& wall_active, double skin, double t) {
  particle.clear();
  wall.clear();
  primitive.clear();
  key.clear();
  const std::vector<std::uint32_t> first = first_primitive(walls);
  at_build.assign(p.x.begin(), p.x.begin() + static_cast<std::ptrdiff_t>(count));
  drift.reset();
  ++builds;
  bool exact = true;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (wall_active[w] &&
        geometry::distance_bound(walls[w].shape).kind == geometry::DistanceBound::Kind::kNone)
      exact = false;
  }
  reach = exact ? (1.0 - 1e-6) * skin : 0.5 * skin;
  time = t;
  pivot_radius.assign(walls.size(), 0.0);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (!wall_active[w]) continue;
    const geometry::Motion& motion = walls[w].motion;
    const geometry::Pose pose = motion.pose(t);
    for (std::size_t i = 0; i < count; ++i) {
      if (p.is_fixed(i)) continue;
      const state::Vec3 x = motion.moves() ? pose.to_body(p.x[i]) : p.x[i];
      if (motion.kind == geometry::Motion::Kind::kRotate)
        pivot_radius[w] = std::max(pivot_radius[w], core::norm(p.x[i] - motion.axis_point));
      geometry::for_each_primitive_near(walls[w].shape, x, p.radius[i] + skin,
                                        [&](const geometry::SurfacePoint& sp) {
                                          particle.push_back(static_cast<std::uint32_t>(i));
                                          wall.push_back(static_cast<std::uint16_t>(w));
                                          primitive.push_back(sp.primitive);
                                          key.push_back(wall_key(first[w] + sp.primitive, p.id[i]));
                                        });
    }
    pivot_radius[w] += reach;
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
    primitive[out] = primitive[e];
    key[out] = key[e];
    kept.push_back(static_cast<std::uint32_t>(e));
    ++out;
  }
  particle.resize(out);
  wall.resize(out);
  primitive.resize(out);
  key.resize(out);
  state::ParticleStore::keep_slots(at_build, slot_after.first(at_build.size()));
}

}  // namespace talus::neighbor
