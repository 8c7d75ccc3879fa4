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
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) r_max = std::max(r_max, p.radius[i]);
  grid_.build(p, 2.0 * r_max + skin);
  const auto& start = grid_.start();
  const auto& items = grid_.items();

  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = p.x[i];
    const int cx = grid_.coord(xi, 0), cy = grid_.coord(xi, 1), cz = grid_.coord(xi, 2);
    for (int z = std::max(0, cz - 1); z <= std::min(grid_.dim(2) - 1, cz + 1); ++z) {
      for (int y = std::max(0, cy - 1); y <= std::min(grid_.dim(1) - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(grid_.dim(0) - 1, cx + 1); ++x) {
          const std::size_t c = grid_.index(x, y, z);
          for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t j = items[k];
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
