#pragma once
// A species: particles of one material and one diameter (or one size distribution), moving or
// glued in place. A case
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
  double diameter = 0.0;  // m; of a size distribution, its largest
  bool fixed = false;
  // Of a size distribution, its smallest diameter (0: every bead is `diameter`).
  double min_diameter = 0.0;
  // The smallest bead: the one the time step must resolve.
  double smallest() const { return min_diameter > 0.0 ? min_diameter : diameter; }
};

// The species' name in output columns: its material's name and its diameter in mm
// ("glass_2mm"; glued beads "glass_3mm_fixed"; a size distribution "glass_1.5-3.5mm").
inline std::string species_label(const Species& s, std::string_view material_name) {
  if (s.min_diameter > 0.0)
    return fmt::format("{}_{:g}-{:g}mm", material_name, 1e3 * s.min_diameter, 1e3 * s.diameter);
  return fmt::format("{}_{:g}mm{}", material_name, 1e3 * s.diameter, s.fixed ? "_fixed" : "");
}

}  // namespace talus::state
