#pragma once
// Geometric roughness: fixed spheres glued to the chute wall, centred on its surface, over
// the whole length and the whole wetted perimeter, at a given area coverage.

#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::chute {

// Throws FillError when a random coverage cannot be reached (random sequential adsorption
// jams near 0.547; regular grids reach pi/4 = 0.785 for square packing).
std::vector<state::ParticleInit> roughness_spheres(const geometry::Chute& chute,
                                                   const chute::RoughnessSpec& spec);

}  // namespace talus::chute
