#pragma once
// How many particles of each species make a mixture of given fractions (PHYSICS.md
// section 4): by total solid volume, by total mass, or by total count.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "talus/insert/size_distribution.hpp"

namespace talus::insert {

struct MixSpecies {
  std::uint16_t species = 0;
  std::uint16_t material = 0;
  double diameter = 0.0;  // m; of a size distribution, its largest
  double density = 0.0;   // kg/m^3
  double fraction = 0.0;  // of the solid volume (fill) or of the mass (inflow); sums to 1
  // A size distribution the beads are drawn from (none: all of `diameter`).
  std::shared_ptr<const SizeDistribution> sizes;
};

// A bead's volume, the mean by number of a size distribution's, m^3.
double bead_volume(const MixSpecies& s);

// N_k = round(f_k V / V_k) for a solid volume V split by volume fractions (V_k: bead_volume).
std::vector<std::size_t> counts_for_volume(const std::vector<MixSpecies>& mix, double volume);
// The solid volume of a mass M with volume fractions f_k: V = M / sum(f_k rho_k).
std::vector<std::size_t> counts_for_mass(const std::vector<MixSpecies>& mix, double mass);
// N particles in all, split so that the volumes follow the fractions.
std::vector<std::size_t> counts_for_total(const std::vector<MixSpecies>& mix, std::size_t total);

// Volume fraction of species k in a set with the given counts.
double volume_fraction(const std::vector<MixSpecies>& mix, const std::vector<std::size_t>& counts,
                       std::size_t k);

}  // namespace talus::insert
