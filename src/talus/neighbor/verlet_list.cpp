#include "talus/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace talus::neighbor {

using core::Vec3;

void VerletList::build(const state::ParticleStore& p, double skin) {
  const std::size_t n = p.size();
  skin_ = skin;
  ++builds_;
  x_at_build_ = p.x;
  first.assign(n + 1, 0);
  second.clear();
  if (n == 0) {
    rev_first.assign(1, 0);
    rev_pair.clear();
    return;
  }

  // The grid covers only the particles' bounding box; a cell is at least one cut-off wide.
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.x[i][a]);
      hi[a] = std::max(hi[a], p.x[i][a]);
    }
    r_max = std::max(r_max, p.radius[i]);
  }
  double cell = 2.0 * r_max + skin;
  // A sparse cloud (a particle far from the rest) must not make the grid huge: widen the
  // cells until there are at most a few per particle. Wider cells stay correct.
  const double max_cells = std::max(1000.0, 4.0 * static_cast<double>(n));
  int dims[3];
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) {
      dims[a] = std::max(1, static_cast<int>(std::floor((hi[a] - lo[a]) / cell)) + 1);
      total *= dims[a];
    }
    if (total <= max_cells) break;
    cell *= 1.5;
  }
  const std::size_t cells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];

  // Counting sort of particles into cells.
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  auto coord = [&](const Vec3& x, int a) {
    return std::min(dims[a] - 1, static_cast<int>((x[a] - lo[a]) / cell));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = coord(p.x[i], 0), cy = coord(p.x[i], 1), cz = coord(p.x[i], 2);
    cell_of_[i] = static_cast<std::uint32_t>((cz * dims[1] + cy) * dims[0] + cx);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = p.x[i];
    const int cx = coord(xi, 0), cy = coord(xi, 1), cz = coord(xi, 2);
    for (int z = std::max(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z) {
      for (int y = std::max(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x) {
          const std::size_t c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
          for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const std::uint32_t j = cell_items_[k];
            if (j <= i) continue;
            if (p.inv_mass[i] == 0.0 && p.inv_mass[j] == 0.0) continue;  // two fixed spheres
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (core::norm2(p.x[j] - xi) < cut * cut) second.push_back(j);
          }
        }
      }
    }
    // Partners in ascending order: the list, and so the force sums, do not depend on the
    // grid's layout.
    std::sort(second.begin() + first[i], second.end());
    first[i + 1] = static_cast<std::uint32_t>(second.size());
  }

  rev_first.assign(n + 1, 0);
  for (std::uint32_t j : second) ++rev_first[j + 1];
  for (std::size_t i = 0; i < n; ++i) rev_first[i + 1] += rev_first[i];
  rev_pair.resize(second.size());
  std::vector<std::uint32_t> fill(rev_first.begin(), rev_first.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) rev_pair[fill[second[k]]++] = k;
  }
}

bool VerletList::needs_rebuild(const state::ParticleStore& p) const {
  if (p.size() != x_at_build_.size()) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (core::norm2(p.x[i] - x_at_build_[i]) > limit2) return true;
  }
  return false;
}

}  // namespace talus::neighbor
