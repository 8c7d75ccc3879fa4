#pragma once
// Which beads the small-bead share phi counts (PHYSICS.md's phi: the small beads' share of the
// volume): those of the smallest species of a chute's mixture, or, with a size distribution,
// every bead below a cut size (collection.cut_size), whatever its species.

#include <cstddef>

namespace talus::measure {

struct SmallRule {
  std::size_t species = 0;    // the small species, when there is no cut size
  double cut_diameter = 0.0;  // m; > 0: the beads of a diameter below it are small

  bool operator()(std::size_t s, double diameter) const {
    return cut_diameter > 0.0 ? diameter < cut_diameter : s == species;
  }
};

}  // namespace talus::measure
