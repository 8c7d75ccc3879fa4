#pragma once
// A species: particles of one material and one diameter. A case numbers its species in the
// order they first appear, and that number is the `species` of the particles and of the
// output files.

#include <cstdint>

namespace talus::state {

struct Species {
  std::uint16_t material = 0;
  double diameter = 0.0;  // m
};

}  // namespace talus::state
