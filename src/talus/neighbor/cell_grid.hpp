#pragma once
// A uniform grid of cells over the particles' bounding box, filled by a counting sort. It
// serves the neighbour search (cells at least one cut-off wide) and the re-ordering of the
// particles in cell order for memory locality.

#include <cstdint>
#include <vector>

#include "talus/neighbor/periodic_box.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::neighbor {

class CellGrid {
 public:
  // Cells at least min_cell wide; widened when the cloud is so sparse that there would be
  // more than four cells per particle (wider cells stay correct for the search).
  // Along a periodic axis of `box` the grid covers the box exactly (positions wrapped into
  // it), with cells of at least min_cell; elsewhere the particles' bounding box.
  void build(const state::ParticleStore& p, double min_cell, const PeriodicBox& box = {});

  int coord(const core::Vec3& x, int a) const {
    // Clamped before the conversion: a position far outside (or not a number) has no int.
    const double c = (x[a] - lo_[a]) / cell_[a];
    if (!(c >= 0.0)) return 0;
    return c >= dims_[a] ? dims_[a] - 1 : static_cast<int>(c);
  }
  std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * dims_[1] + cy) * dims_[0] + cx;
  }
  int dim(int a) const { return dims_[a]; }
  // Particles of cell c: items()[start()[c] .. start()[c + 1]), in slot order.
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& items() const { return items_; }

 private:
  core::Vec3 lo_;
  core::Vec3 cell_{1.0, 1.0, 1.0};
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> items_;
  std::vector<std::uint32_t> fill_;
};

}  // namespace talus::neighbor
