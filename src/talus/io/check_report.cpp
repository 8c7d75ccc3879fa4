#include "talus/io/check_report.hpp"

#include <fmt/format.h>

#include <cmath>

namespace talus::io {

std::string check_report(const Case& c) {
  const TimingReport t = analyse_timing(c);
  const double dt = c.settings.time_step;
  const double steps = std::ceil(c.end_time / dt - 0.5);
  std::string out = fmt::format("{}: valid\n", c.file);
  out +=
      fmt::format("time step {:.4g} s, end time {:.4g} s: {:.0f} steps\n", dt, c.end_time, steps);
  out += fmt::format("{} particles, {} walls, neighbour skin {:.4g} m\n", c.particles.size(),
                     c.walls.size(), c.settings.skin);
  if (!t.species.empty()) {
    out +=
        fmt::format("\n{:<12} {:>10} {:>8} {:>12} {:>9} {:>14} {:>14}\n", "material", "diameter/m",
                    "count", "T_Rayleigh/s", "dt/T_R", "t_contact/s", "steps/contact");
    for (const SpeciesTiming& s : t.species)
      out += fmt::format("{:<12} {:>10.4g} {:>8} {:>12.4g} {:>9.3f} {:>14.4g} {:>14.1f}\n",
                         s.material, s.diameter, s.count, s.rayleigh_time, dt / s.rayleigh_time,
                         s.contact_time, s.contact_time / dt);
    out += fmt::format(
        "(Hertz contact time at a typical impact speed of {:.3g} m/s, the shortest "
        "of the sphere-sphere and sphere-wall contacts)\n",
        t.typical_speed);
  }
  const double ps = steps * static_cast<double>(c.particles.size());
  out += fmt::format(
      "\nestimated cost: {:.3g} particle-steps, about {:.3g} s on one core at "
      "{:.2g} particle-steps/s\n",
      ps, ps / kEstimateParticleStepsPerSecond, kEstimateParticleStepsPerSecond);
  for (const std::string& w : c.warnings) out += fmt::format("warning: {}\n", w);
  return out;
}

}  // namespace talus::io
