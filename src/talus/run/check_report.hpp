#pragma once
// What `talus check` prints: the derived quantities a DEM user looks at before a run.

#include <string>

#include "talus/config/case_file.hpp"

namespace talus::run {

// Particle-steps per second assumed for the cost estimate: `make bench`'s dense bed (about
// 2.6 contacts per bead) on one core of the 2-core development machine (bench/README.md).
inline constexpr double kEstimateParticleStepsPerSecond = 6.0e6;

std::string check_report(const config::Case& c);

}  // namespace talus::run
