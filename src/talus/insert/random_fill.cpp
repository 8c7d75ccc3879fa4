#include "talus/insert/random_fill.hpp"

#include "talus/core/constants.hpp"
#include "talus/core/stop_signal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace talus::insert {

// A dense grid over the region's box holding the spheres placed so far (and the existing
// ones that reach into the box), for O(1) overlap checks.
class OccupancyGrid {
 public:
  OccupancyGrid(const core::Vec3& lo, const core::Vec3& hi, double cell) : lo_(lo), cell_(cell) {
    for (int a = 0; a < 3; ++a)
      dims_[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / cell)));
    cells_.resize(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]);
  }

  void add(const core::Vec3& x, double r) {
    const std::size_t c = index(x);
    cells_[c].push_back(items_.size());
    items_.push_back({x, r});
  }

  bool free(const core::Vec3& x, double r) const {
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = coord(x, a);
    for (int z = std::max(0, c[2] - 1); z <= std::min(dims_[2] - 1, c[2] + 1); ++z)
      for (int y = std::max(0, c[1] - 1); y <= std::min(dims_[1] - 1, c[1] + 1); ++y)
        for (int xx = std::max(0, c[0] - 1); xx <= std::min(dims_[0] - 1, c[0] + 1); ++xx)
          for (std::size_t k :
               cells_[(static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + xx]) {
            const double cut = r + items_[k].r;
            if (core::norm2(items_[k].x - x) < cut * cut) return false;
          }
    return true;
  }

 private:
  struct Item {
    core::Vec3 x;
    double r;
  };
  int coord(const core::Vec3& x, int a) const {
    return std::clamp(static_cast<int>((x[a] - lo_[a]) / cell_), 0, dims_[a] - 1);
  }
  std::size_t index(const core::Vec3& x) const {
    return (static_cast<std::size_t>(coord(x, 2)) * dims_[1] + coord(x, 1)) * dims_[0] +
           coord(x, 0);
  }
  core::Vec3 lo_;
  double cell_;
  int dims_[3];
  std::vector<std::vector<std::size_t>> cells_;
  std::vector<Item> items_;
};

Placer::Placer(const Region& region, const state::ParticleStore& existing, double r_max)
    : region_(region) {
  for (std::size_t i = 0; i < existing.size(); ++i) r_max = std::max(r_max, existing.radius[i]);
  grid_ = std::make_unique<OccupancyGrid>(region.lo, region.hi, 2.0 * r_max);
  for (std::size_t i = 0; i < existing.size(); ++i) {
    bool near = true;
    for (int a = 0; a < 3; ++a)
      near = near && existing.x[i][a] > region.lo[a] - 2.0 * r_max &&
             existing.x[i][a] < region.hi[a] + 2.0 * r_max;
    if (near) grid_->add(existing.x[i], existing.radius[i]);
  }
}

Placer::~Placer() = default;

bool Placer::place(double r, core::Rng& rng, int max_tries, core::Vec3& at) {
  for (int attempt = 0; attempt < max_tries; ++attempt) {
    const core::Vec3 x{rng.uniform(region_.lo.x, region_.hi.x),
                       rng.uniform(region_.lo.y, region_.hi.y),
                       rng.uniform(region_.lo.z, region_.hi.z)};
    if (!region_.contains(x, r) || !grid_->free(x, r)) continue;
    grid_->add(x, r);
    at = x;
    return true;
  }
  return false;
}

std::vector<state::ParticleInit> random_fill(const std::vector<MixSpecies>& mix,
                                             const std::vector<std::size_t>& counts,
                                             const Region& region,
                                             const state::ParticleStore& existing, core::Rng& rng,
                                             int max_tries) {
  std::vector<std::size_t> order;
  double r_max = 0.0;
  for (std::size_t k = 0; k < mix.size(); ++k) {
    order.insert(order.end(), counts[k], k);
    r_max = std::max(r_max, 0.5 * mix[k].diameter);
  }
  // Fisher-Yates with our own generator, so the order is the same on every platform.
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);

  Placer placer(region, existing, r_max);
  // A species of a size distribution draws its sizes from a sampler of its own, seeded from
  // the fill's generator (only then, so that a fill of single sizes draws as it always did).
  std::vector<SizeSampler> sizes(mix.size());
  for (std::size_t k = 0; k < mix.size(); ++k) {
    if (mix[k].sizes) sizes[k] = SizeSampler(*mix[k].sizes, rng.next());
  }
  std::vector<state::ParticleInit> out;
  out.reserve(order.size());
  for (std::size_t k : order) {
    if ((out.size() & 0xfff) == 0) core::stop_if_requested("placing the fill");
    state::ParticleInit p;
    p.species = mix[k].species;
    p.material = mix[k].material;
    p.radius = 0.5 * (mix[k].sizes ? sizes[k].peek() : mix[k].diameter);
    if (!placer.place(p.radius, rng, max_tries, p.position))
      throw FillError(
          fmt::format("no free place for particle {} of {} after {} tries: the region "
                      "is too full for a random fill",
                      out.size() + 1, order.size(), max_tries));
    if (mix[k].sizes) sizes[k].commit(core::sphere_mass(p.radius, mix[k].density));
    out.push_back(p);
  }
  return out;
}

}  // namespace talus::insert
