#pragma once
// A uniform grid of cells over the particles' bounding box, filled by a counting sort. It
// serves the neighbour search (cells at least one cut-off wide) and the re-ordering of the
// particles in cell order for memory locality.
//
// The cells are numbered along the grid's axes 0 (fastest), 1 and 2 (slowest), which are the
// world's axes with the one of most cells last: a cell's neighbours along the slowest axis
// are then the fewest cells away in the numbering (a chute's beads in slabs across it, a flat
// bed's in columns), so that in cell order a particle's partners lie nearer it in memory, and
// a split of the particles in two for two threads cuts the cloud across its longest side,
// where the fewest partners fall on either side of the cut.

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
  //
  // With `rows` < p.size(), the grid is that of particles [0, rows) alone (a split run's own),
  // and the others (its ghosts) are placed in it too, clamped into the edge cells when
  // outside: a cell then lists its first particles before the others (others_from), and a
  // partner within one cell of a first particle is still in a cell next to its cell.
  void build(const state::ParticleStore& p, double min_cell, const PeriodicBox& box = {},
             std::size_t rows = ~std::size_t{0});

  // The world axis (0 x, 1 y, 2 z) of grid axis g.
  int axis(int g) const { return axis_[g]; }
  // The cell coordinate of x along grid axis g.
  int coord(const core::Vec3& x, int g) const {
    // Clamped before the conversion: a position far outside (or not a number) has no int.
    const double c = (x[axis_[g]] - lo_[g]) / cell_[g];
    if (!(c >= 0.0)) return 0;
    return c >= dims_[g] ? dims_[g] - 1 : static_cast<int>(c);
  }
  // The cell at coordinates c0, c1, c2 along grid axes 0, 1, 2.
  std::size_t index(int c0, int c1, int c2) const {
    return (static_cast<std::size_t>(c2) * dims_[1] + c1) * dims_[0] + c0;
  }
  int dim(int g) const { return dims_[g]; }  // cells along grid axis g
  // Particles of cell c: items()[start()[c] .. start()[c + 1]), in slot order.
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& items() const { return items_; }
  // Built with rows < p.size(): where each cell's particles from `rows` on start in items(),
  // and the particles before `rows` in the cells before c (their first slot, in cell order).
  const std::vector<std::uint32_t>& others_from() const { return others_from_; }
  const std::vector<std::uint32_t>& firsts_before() const { return firsts_before_; }

 private:
  // By grid axis.
  int axis_[3] = {0, 1, 2};
  core::Vec3 lo_;
  core::Vec3 cell_{1.0, 1.0, 1.0};
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> items_;
  std::vector<std::uint32_t> fill_;
  std::vector<std::uint32_t> others_from_, firsts_before_;
};

}  // namespace talus::neighbor
