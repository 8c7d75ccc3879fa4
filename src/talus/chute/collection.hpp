#pragma once
// The collection bin (PHYSICS.md section 5): the recorded exits assigned to n partitions,
// bin 1 (index 0) the bottom of the flow, bin n the top, in two ways:
// - layers: by the height above the wall of the grain's lowest point as it crossed the exit
//   plane, in n equal layers of the local flow depth. The depth is the 90th percentile of the
//   crossing heights of the grains' tops within a time window around the crossing, widened until it
//   holds at least 30 grains: one grain thrown high cannot move it, and a thin fast sheet
//   of a few grains still gets a depth.
// - ballistic: the particle flies on under gravity from its exit state and lands in a bin
//   whose partition walls stand at given horizontal distances from the lip, `drop` below it.
//   Without given walls they are put where they split the collected mass equally.

#include <string>
#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/chute/exit_removal.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/measure/segregation.hpp"
#include "talus/measure/small_rule.hpp"

namespace talus::chute {

struct Bin {
  double mass = 0.0;                // kg
  std::vector<std::size_t> counts;  // per species
  double phi = 0.0;                 // small-particle volume fraction (Eq. 1)
};

struct Collection {
  std::string method;
  std::vector<Bin> bins;
  std::vector<double> walls;  // ballistic: partition walls used, m from the lip
  bool walls_from_mass_split = false;
  double segregation_intensity = 0.0;  // S against phi_bar
};

// Bin index of each record, by the layer method.
std::vector<int> layer_bins(const std::vector<chute::ExitRecord>& records, int partitions);

// Horizontal landing distance from the lip of each record's free flight, m.
std::vector<double> landing_distances(const std::vector<chute::ExitRecord>& records,
                                      const geometry::Chute& chute, double drop);

// Bin index by landing distance: walls ascending, bin k between walls k-1 and k.
std::vector<int> ballistic_bins(const std::vector<double>& landing,
                                const std::vector<double>& walls);

// Walls that split the records' mass into equal parts by landing distance.
std::vector<double> equal_mass_walls(const std::vector<chute::ExitRecord>& records,
                                     const std::vector<double>& landing, int partitions);

// Tallies per bin, phi of the small beads (by the rule; volumes from the records' radii) and
// S against phi_bar over the bins that are not empty (an empty bin has no phi).
Collection tally(std::string method, const std::vector<chute::ExitRecord>& records,
                 const std::vector<int>& bin_of, int partitions, std::size_t species_count,
                 const measure::SmallRule& small_rule, double phi_bar);

Collection collect(const std::vector<chute::ExitRecord>& records, const geometry::Chute& chute,
                   const chute::CollectionSpec& spec, chute::CollectionSpec::Method method,
                   std::size_t species_count, const measure::SmallRule& small_rule, double phi_bar);

}  // namespace talus::chute
