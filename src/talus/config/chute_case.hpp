#pragma once
// The chute part of a case file: [chute], [fill] or [inflow], [collection], [[monitors]].

#include <vector>

#include "talus/config/case_file.hpp"
#include "talus/io/toml_reader.hpp"

namespace talus::config {

// Reads the chute tables into c.chute, adds their species, sets gravity from the
// inclination and puts the chute's walls in c.walls (for the checks; the run builds them).
void read_chute_case(io::TableReader& root, Case& c, const std::vector<state::Material>& materials);

}  // namespace talus::config
