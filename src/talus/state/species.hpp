#pragma once
// A species: particles of one material and one diameter, moving or glued in place. A case
// numbers its species in the order they first appear, and that number is the `species` of the
// particles and of the output files. Glued beads (a rough base) are a species of their own,
// so that no table mixes them with the moving beads of their size.

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace talus::state {

struct Species {
  std::uint16_t material = 0;
  double diameter = 0.0;  // m
  bool fixed = false;
};

// The species' name in output columns: its material's name and its diameter in mm
// ("glass_2mm"; glued beads "glass_3mm_fixed").
inline std::string species_label(const Species& s, std::string_view material_name) {
  return fmt::format("{}_{:g}mm{}", material_name, 1e3 * s.diameter, s.fixed ? "_fixed" : "");
}

}  // namespace talus::state
