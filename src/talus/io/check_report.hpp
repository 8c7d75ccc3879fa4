#pragma once
// What `talus check` prints: the derived quantities a DEM user looks at before a run.

#include <string>

#include "talus/io/case_file.hpp"

namespace talus::io {

// Particle-steps per second assumed for the cost estimate: the median of `make bench`'s
// dense case on one core of the development machine (see bench/README.md).
inline constexpr double kEstimateParticleStepsPerSecond = 5.0e6;

std::string check_report(const Case& c);

}  // namespace talus::io
