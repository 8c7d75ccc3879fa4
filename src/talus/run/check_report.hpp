#pragma once
// What `talus check` prints: the derived quantities a DEM user looks at before a run.

#include <string>

#include "talus/config/case_file.hpp"

namespace talus::run {

// Particle-steps per second assumed for the cost estimate when the case starts with no
// particles to time (an inflow): a dense bed on one core of a 2-core machine like the
// development one (bench/README.md).
inline constexpr double kEstimateParticleStepsPerSecond = 6.0e6;

// The report. It places a chute's fill as the run's first attempt would (so a fill that does
// not fit, or would not fit in memory, is refused here as by the run: InputError) and times a
// few hundred steps of the case's own start, on one thread, for the cost estimate.
std::string check_report(const config::Case& c);

}  // namespace talus::run
