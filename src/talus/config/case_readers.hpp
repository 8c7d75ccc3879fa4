#pragma once
// Readers shared by the parts of the case file.

#include <cstdint>
#include <string_view>
#include <vector>

#include "talus/config/case_file.hpp"
#include "talus/io/toml_reader.hpp"

namespace talus::config {

// The index of the material named by `key`; an error lists the defined names.
std::uint16_t material_index(io::TableReader& r, std::string_view key,
                             const std::vector<state::Material>& materials);
// A triangle mesh from the STL file of the table's `file` (relative to the case file), with
// its `scale`, `rotate` ({ axis, angle_deg }) and `translate`; corners it merged are a warning
// in c.warnings, a bad facet an error naming the file, the facet and its line.
geometry::TriangleMesh read_mesh(io::TableReader& r, Case& c);
// The species of this material and diameter, moving or glued (fixed), added when new.
std::uint16_t species_index(std::vector<state::Species>& species, std::uint16_t material,
                            double diameter, bool fixed = false);

// A species entry's sizes: its `diameter`, or a size distribution (`distribution` =
// "lognormal", "normal", "uniform" or "table", with their keys), as [[insert]] gives them.
insert::SizeDistribution read_sizes(io::TableReader& e);
// [[insert]] into c.inserts (their species into c.species); [[outlets]] into c.outlets;
// [[sensors]] into c.outputs (after every species is known: they count per species).
void read_inserts(io::TableReader& root, Case& c, const std::vector<state::Material>& materials);
void read_outlets(io::TableReader& root, Case& c);
void read_sensors(io::TableReader& root, Case& c);

}  // namespace talus::config
