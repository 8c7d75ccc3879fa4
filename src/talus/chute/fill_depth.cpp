#include "talus/chute/fill_depth.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "talus/neighbor/periodic_box.hpp"

namespace talus::chute {

namespace {

// The largest moving bead's diameter: the cell size the surface is read at (0: none moves).
double largest_moving_diameter(const state::ParticleStore& p) {
  double d_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fixed(i)) d_max = std::max(d_max, 2.0 * p.radius[i]);
  }
  return d_max;
}

}  // namespace

double fill_depth_at_gate(const state::ParticleStore& p, const geometry::Chute& chute) {
  const double d_max = largest_moving_diameter(p);
  if (d_max == 0.0) return 0.0;
  const double gate = chute.spec().gate;
  std::map<long, double> top;  // highest grain top per transverse cell
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i) || p.x[i].x < gate - 2.0 * d_max || p.x[i].x > gate) continue;
    const long cell = std::lround(std::floor(p.x[i].y / d_max));
    // Along n from the section's lowest point at the gate.
    const double h = p.x[i].z + p.radius[i] - chute.spec().base->elevation(gate);
    auto [it, fresh] = top.emplace(cell, h);
    if (!fresh) it->second = std::max(it->second, h);
  }
  if (top.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [cell, h] : top) sum += h;
  return sum / static_cast<double>(top.size());
}

double bed_surface_height(const state::ParticleStore& p, const geometry::Chute& chute) {
  const double d_max = largest_moving_diameter(p);
  if (d_max == 0.0) return 0.0;
  // Into the period (beads drift past it between two wraps of the neighbour search).
  const double length = chute.spec().length;
  const double width =
      chute.spec().section->is_flat() ? 2.0 * chute.spec().section->half_width(0.0) : 0.0;
  std::map<std::pair<long, long>, double> top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    const double s = neighbor::wrap_into(p.x[i].x, 0.0, length),
                 t = neighbor::wrap_into(p.x[i].y, -0.5 * width, width);
    const std::pair<long, long> cell{std::lround(std::floor(s / d_max)),
                                     std::lround(std::floor(t / d_max))};
    const double h = p.x[i].z + p.radius[i] - chute.spec().base->elevation(p.x[i].x);
    auto [it, fresh] = top.emplace(cell, h);
    if (!fresh) it->second = std::max(it->second, h);
  }
  double sum = 0.0;
  for (const auto& [cell, h] : top) sum += h;
  return sum / static_cast<double>(top.size());
}

}  // namespace talus::chute
