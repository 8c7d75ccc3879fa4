#pragma once
// Random sequential placement of spheres without overlaps: a well-mixed mixture of exact
// composition in a region, clear of the particles already there.

#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "talus/core/rng.hpp"
#include "talus/insert/composition.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::insert {

struct Region {
  core::Vec3 lo, hi;  // bounding box
  // Whether a sphere of radius r centred at x lies inside (clear of the walls).
  std::function<bool(const core::Vec3&, double)> contains;
};

class FillError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OccupancyGrid;

// Places spheres one by one at random positions in a region, clear of each other and of the
// particles there before: a grid over the region's box holds them for O(1) overlap tests.
// Build one per batch of insertions; r_max is the largest radius it will be asked to place.
class Placer {
 public:
  Placer(const Region& region, const state::ParticleStore& existing, double r_max);
  ~Placer();
  Placer(const Placer&) = delete;
  Placer& operator=(const Placer&) = delete;
  // A free place for a sphere of radius r, found in at most max_tries random draws, and taken;
  // false when none was found.
  bool place(double r, core::Rng& rng, int max_tries, core::Vec3& at);

 private:
  const Region& region_;
  std::unique_ptr<OccupancyGrid> grid_;
};

// Places counts[k] spheres of mix[k] in a random order (so the species are mixed) at random
// positions in the region, clear of each other and of `existing`. Throws FillError when a
// sphere finds no free place in max_tries attempts: the region is too full.
std::vector<state::ParticleInit> random_fill(const std::vector<MixSpecies>& mix,
                                             const std::vector<std::size_t>& counts,
                                             const Region& region,
                                             const state::ParticleStore& existing, core::Rng& rng,
                                             int max_tries = 2000);

}  // namespace talus::insert
