#pragma once
// A species: particles of one material and one diameter. A case numbers its species in the
// order they first appear, and that number is the `species` of the particles and of the
// output files.

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace talus::state {

struct Species {
  std::uint16_t material = 0;
  double diameter = 0.0;  // m
};

// The species' name in output columns: its material's name and its diameter in mm
// ("glass_2mm").
inline std::string species_label(const Species& s, std::string_view material_name) {
  return fmt::format("{}_{:g}mm", material_name, 1e3 * s.diameter);
}

}  // namespace talus::state
