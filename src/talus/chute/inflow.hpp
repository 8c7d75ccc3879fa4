#pragma once
// Continuous inflow, the paper's numerical mode (PHYSICS.md section 4): particles enter
// through an inlet at a given s at a mass flow rate with given mass fractions, for a
// duration, without overlaps. It is an insertion at a rate (insert::Insertion) into a stretch
// of the chute's section: each batch puts in the mass due by the next, split between the
// species by their mass fractions and within a size distribution by its classes, each within
// half a bead of its share; beads that find no place wait for the next batch.

#include "talus/chute/chute_case.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/insert/insertion.hpp"

namespace talus::chute {

// The inlet: a stretch of the section four large diameters long about the inflow's position,
// its upper two thirds, from t = 0 to the inflow's duration, a batch every 2 ms.
insert::InsertSpec inflow_insertion(const geometry::Chute& chute, const InflowSpec& inflow);

}  // namespace talus::chute
