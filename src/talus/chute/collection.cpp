#include "talus/chute/collection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "talus/core/constants.hpp"
#include "talus/measure/segregation.hpp"

namespace talus::chute {

std::vector<int> layer_bins(const std::vector<chute::ExitRecord>& records, int partitions) {
  const std::size_t n = records.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return records[a].time < records[b].time; });
  constexpr std::size_t kMinWindow = 30;
  std::vector<int> bin(n, 0);
  std::vector<double> tops;
  for (std::size_t rank = 0; rank < n; ++rank) {
    const double t = records[order[rank]].time;
    double half = 0.005;
    std::size_t lo = rank, hi = rank;
    for (;;) {
      while (lo > 0 && records[order[lo - 1]].time >= t - half) --lo;
      while (hi + 1 < n && records[order[hi + 1]].time <= t + half) ++hi;
      if (hi - lo + 1 >= std::min(kMinWindow, n)) break;
      half *= 2.0;
    }
    tops.clear();
    for (std::size_t k = lo; k <= hi; ++k)
      tops.push_back(records[order[k]].height + records[order[k]].radius);
    const std::size_t q = static_cast<std::size_t>(0.9 * static_cast<double>(tops.size() - 1));
    std::nth_element(tops.begin(), tops.begin() + static_cast<std::ptrdiff_t>(q), tops.end());
    const double depth = tops[q];
    // The grain's lowest point, not its centre: grains lying side by side on the wall share
    // a layer whatever their size (centres would put small grains lower by their size alone).
    const auto& r = records[order[rank]];
    const double frac = depth > 0.0 ? std::max(0.0, r.height - r.radius) / depth : 0.0;
    bin[order[rank]] = std::clamp(static_cast<int>(frac * partitions), 0, partitions - 1);
  }
  return bin;
}

std::vector<double> landing_distances(const std::vector<chute::ExitRecord>& records,
                                      const geometry::Chute& chute, double drop) {
  const core::Vec3 ws = chute.world_s(), wn = chute.world_n();
  const double g = chute.spec().gravity;
  const double lip = chute.spec().base->elevation(chute.spec().length);
  std::vector<double> out;
  out.reserve(records.size());
  for (const auto& r : records) {
    // World position relative to the lip (x horizontal away from the chute, z up), and velocity.
    const double n = r.position.z - lip;
    const double x0 = n * wn.x, z0 = n * wn.z;
    const double vx = r.velocity.x * ws.x + r.velocity.z * wn.x;
    const double vz = r.velocity.x * ws.z + r.velocity.z * wn.z;
    // z0 + vz t - g t^2 / 2 = -drop
    const double t = (vz + std::sqrt(vz * vz + 2.0 * g * (z0 + drop))) / g;
    out.push_back(x0 + vx * t);
  }
  return out;
}

std::vector<int> ballistic_bins(const std::vector<double>& landing,
                                const std::vector<double>& walls) {
  std::vector<int> bin;
  bin.reserve(landing.size());
  for (double x : landing)
    bin.push_back(
        static_cast<int>(std::upper_bound(walls.begin(), walls.end(), x) - walls.begin()));
  return bin;
}

std::vector<double> equal_mass_walls(const std::vector<chute::ExitRecord>& records,
                                     const std::vector<double>& landing, int partitions) {
  std::vector<std::size_t> order(records.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return landing[a] < landing[b]; });
  double total = 0.0;
  for (const auto& r : records) total += r.mass;
  std::vector<double> walls;
  double acc = 0.0;
  int next = 1;
  for (std::size_t k = 0; k < order.size() && next < partitions; ++k) {
    acc += records[order[k]].mass;
    // (relative tolerance: equal masses summed in any order must split evenly)
    if (acc >= total * next / partitions * (1.0 - 1e-12)) {
      const double here = landing[order[k]];
      const double after = k + 1 < order.size() ? landing[order[k + 1]] : here;
      walls.push_back(0.5 * (here + after));
      ++next;
    }
  }
  while (static_cast<int>(walls.size()) < partitions - 1)
    walls.push_back(walls.empty() ? 0.0 : walls.back());
  return walls;
}

Collection tally(std::string method, const std::vector<chute::ExitRecord>& records,
                 const std::vector<int>& bin_of, int partitions, std::size_t species_count,
                 const measure::SmallRule& small_rule, double phi_bar) {
  Collection c;
  c.method = std::move(method);
  c.bins.assign(static_cast<std::size_t>(partitions),
                Bin{0.0, std::vector<std::size_t>(species_count, 0), 0.0});
  std::vector<double> small(partitions, 0.0), all(partitions, 0.0);
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto b = static_cast<std::size_t>(bin_of[k]);
    const auto& r = records[k];
    c.bins[b].mass += r.mass;
    ++c.bins[b].counts[r.species];
    const double v = core::sphere_volume(r.radius);
    all[b] += v;
    if (small_rule(r.species, 2.0 * r.radius)) small[b] += v;
  }
  // S over the bins that hold anything: an empty bin has no composition.
  std::vector<double> phi;
  for (int b = 0; b < partitions; ++b) {
    c.bins[b].phi = measure::small_fraction(small[b], all[b]);
    if (all[b] > 0.0) phi.push_back(c.bins[b].phi);
  }
  c.segregation_intensity = measure::segregation_intensity(phi, phi_bar);
  return c;
}

Collection collect(const std::vector<chute::ExitRecord>& records, const geometry::Chute& chute,
                   const chute::CollectionSpec& spec, chute::CollectionSpec::Method method,
                   std::size_t species_count, const measure::SmallRule& small_rule,
                   double phi_bar) {
  if (method == chute::CollectionSpec::Method::kLayers)
    return tally("layers", records, layer_bins(records, spec.partitions), spec.partitions,
                 species_count, small_rule, phi_bar);
  const std::vector<double> landing = landing_distances(records, chute, spec.drop);
  const bool split = spec.walls.empty();
  const std::vector<double> walls =
      split ? equal_mass_walls(records, landing, spec.partitions) : spec.walls;
  Collection c = tally("ballistic", records, ballistic_bins(landing, walls), spec.partitions,
                       species_count, small_rule, phi_bar);
  c.walls = walls;
  c.walls_from_mass_split = split;
  return c;
}

}  // namespace talus::chute
