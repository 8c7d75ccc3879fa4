#include "talus/neighbor/cell_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "talus/core/error.hpp"

namespace talus::neighbor {

namespace {
// Cells along one axis, clamped before the conversion to int (a blown-up extent has none).
int cell_count(double cells, double max_cells) {
  return cells < 1.0 ? 1 : static_cast<int>(std::min(cells, max_cells + 1.0));
}
}  // namespace

void CellGrid::build(const state::ParticleStore& p, double min_cell, const PeriodicBox& box,
                     std::size_t rows) {
  const std::size_t n = p.size();
  rows = std::min(rows, n);
  // First by world axis.
  core::Vec3 lo, hi, width;
  int dims[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::numeric_limits<double>::max();
    hi[a] = -std::numeric_limits<double>::max();
  }
  for (std::size_t i = 0; i < rows; ++i) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p.x[i][a]);
      hi[a] = std::max(hi[a], p.x[i][a]);
    }
  }
  if (rows == 0) lo = hi = {};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(hi[a] - lo[a]))
      throw core::SimulationError(fmt::format(
          "a particle's position along {} is not finite: the state has blown up", "xyz"[a]));
  }
  double cell = min_cell > 0.0 ? min_cell : 1.0;
  const double max_cells = std::max(1000.0, 4.0 * static_cast<double>(rows));
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (box.periodic[a]) {
        // Whole cells across the period, each at least `cell` wide.
        lo[a] = box.lo[a];
        dims[a] = cell_count(std::floor(box.length(a) / cell), max_cells);
        width[a] = box.length(a) / dims[a];
      } else {
        dims[a] = cell_count(std::floor((hi[a] - lo[a]) / cell) + 1.0, max_cells);
        width[a] = cell;
      }
      total *= dims[a];
    }
    if (total <= max_cells) break;
    cell *= 1.5;
  }
  // The axis of most cells slowest (the later one on a tie), the other two in world order.
  int slowest = 2;
  for (int a = 1; a >= 0; --a)
    if (dims[a] > dims[slowest]) slowest = a;
  for (int a = 0, g = 0; a < 3; ++a)
    if (a != slowest) axis_[g++] = a;
  axis_[2] = slowest;
  for (int g = 0; g < 3; ++g) {
    lo_[g] = lo[axis_[g]];
    cell_[g] = width[axis_[g]];
    dims_[g] = dims[axis_[g]];
  }
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_of_.resize(n);
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] =
        static_cast<std::uint32_t>(index(coord(p.x[i], 0), coord(p.x[i], 1), coord(p.x[i], 2)));
    ++start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(n);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) items_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  others_from_.clear();
  firsts_before_.clear();
  if (rows == n) return;
  // Each cell's items are in slot order: the first particles, then the others.
  others_from_.assign(start_.begin(), start_.end() - 1);
  firsts_before_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < rows; ++i) ++others_from_[cell_of_[i]];
  for (std::size_t c = 0; c < cells; ++c)
    firsts_before_[c + 1] = firsts_before_[c] + (others_from_[c] - start_[c]);
}

}  // namespace talus::neighbor
