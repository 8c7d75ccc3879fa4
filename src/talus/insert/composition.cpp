#include "talus/insert/composition.hpp"

#include <cmath>

#include "talus/core/constants.hpp"

namespace talus::insert {

double bead_volume(const MixSpecies& s) {
  return s.sizes ? s.sizes->mean_volume() : core::sphere_volume(0.5 * s.diameter);
}

namespace {
double volume_of(const MixSpecies& s) { return bead_volume(s); }
}  // namespace

std::vector<std::size_t> counts_for_volume(const std::vector<MixSpecies>& mix, double volume) {
  std::vector<std::size_t> n;
  for (const auto& s : mix)
    n.push_back(static_cast<std::size_t>(std::llround(s.fraction * volume / volume_of(s))));
  return n;
}

std::vector<std::size_t> counts_for_mass(const std::vector<MixSpecies>& mix, double mass) {
  double rho = 0.0;
  for (const auto& s : mix) rho += s.fraction * s.density;
  return counts_for_volume(mix, mass / rho);
}

std::vector<std::size_t> counts_for_total(const std::vector<MixSpecies>& mix, std::size_t total) {
  // N_k proportional to f_k / V_k; the remainder after rounding down goes to the largest
  // remainders, so the counts add up exactly.
  double sum = 0.0;
  for (const auto& s : mix) sum += s.fraction / volume_of(s);
  std::vector<std::size_t> n(mix.size());
  std::vector<double> rest(mix.size());
  std::size_t given = 0;
  for (std::size_t k = 0; k < mix.size(); ++k) {
    const double exact = static_cast<double>(total) * mix[k].fraction / volume_of(mix[k]) / sum;
    n[k] = static_cast<std::size_t>(std::floor(exact));
    rest[k] = exact - static_cast<double>(n[k]);
    given += n[k];
  }
  while (given < total) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < mix.size(); ++k) {
      if (rest[k] > rest[best]) best = k;
    }
    ++n[best];
    rest[best] = -1.0;
    ++given;
  }
  return n;
}

double volume_fraction(const std::vector<MixSpecies>& mix, const std::vector<std::size_t>& counts,
                       std::size_t k) {
  double all = 0.0;
  for (std::size_t j = 0; j < mix.size(); ++j)
    all += static_cast<double>(counts[j]) * volume_of(mix[j]);
  return all > 0.0 ? static_cast<double>(counts[k]) * volume_of(mix[k]) / all : 0.0;
}

}  // namespace talus::insert
