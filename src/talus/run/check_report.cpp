#include "talus/run/check_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "talus/chute/chute_run.hpp"
#include "talus/core/constants.hpp"

namespace talus::run {

std::string check_report(const config::Case& c) {
  const config::TimingReport t = config::analyse_timing(c);
  const double dt = c.settings.time_step;
  const double steps = std::ceil(c.end_time / dt - 0.5);
  std::string out = fmt::format("{}: valid\n", c.file);
  out += fmt::format(
      "time step {:.4g} s, end time {:.4g} s: {} steps\n", dt, c.end_time,
      steps < config::kWarnSteps ? fmt::format("{:.0f}", steps) : fmt::format("{:.3g}", steps));
  out += fmt::format("{} particles, {} walls, neighbour skin {:.4g} m\n", c.particles.size(),
                     c.walls.size(), c.settings.skin);
  if (!t.species.empty()) {
    out +=
        fmt::format("\n{:<12} {:>10} {:>8} {:>12} {:>9} {:>14} {:>14}\n", "material", "diameter/m",
                    "count", "T_Rayleigh/s", "dt/T_R", "t_contact/s", "steps/contact");
    for (const config::SpeciesTiming& s : t.species)
      out += fmt::format("{:<12} {:>10.4g} {:>8} {:>12.4g} {:>9.3f} {:>14.4g} {:>14.1f}\n",
                         s.material, s.diameter, s.count, s.rayleigh_time, dt / s.rayleigh_time,
                         s.contact_time, s.contact_time / dt);
    const std::string_view model = contact::kModelNames[c.table.model()];
    if (model == contact::HertzMindlin::kName)
      out += fmt::format(
          "(Hertz contact time at a typical impact speed of {:.3g} m/s, the shortest "
          "of the sphere-sphere and sphere-wall contacts)\n",
          t.typical_speed);
    else
      out += fmt::format(
          "({} contact time, the same at any impact speed, the shortest of the sphere-sphere "
          "and sphere-wall contacts)\n",
          model);
  }
  double particles = static_cast<double>(c.particles.size());
  if (c.chute) {
    const auto& cc = *c.chute;
    const geometry::Chute chute(cc.chute);
    out += fmt::format("\nchute: {} m at {} degrees, {} cross-section {} m deep, {} base{}\n",
                       cc.chute.length, cc.chute.inclination_deg, cc.chute.section->shape(),
                       cc.chute.section->depth(), cc.chute.base->kind(),
                       cc.chute.gate > 0 ? fmt::format(", gate at s = {} m", cc.chute.gate) : "");
    if (cc.fill) {
      double per_particle = 0.0;  // mean solid volume per particle of the mixture
      double sum = 0.0;
      for (const auto& m : cc.fill->mix) sum += m.fraction / core::sphere_volume(0.5 * m.diameter);
      per_particle = 1.0 / sum;
      if (cc.fill->mode == chute::FillSpec::Mode::kFraction) {
        const double volume = 0.6 * chute::bed_volume(chute, cc.fill->target);
        particles = volume / per_particle;
        out += fmt::format(
            "fill: f = {} at the gate: about {:.0f} particles ({:.3g} kg), settled packing 0.6 "
            "assumed\n",
            cc.fill->target, particles, volume * cc.fill->mix.front().density);
      } else if (cc.fill->mode == chute::FillSpec::Mode::kCount) {
        particles = cc.fill->target;
      } else {
        double rho = 0.0;
        for (const auto& m : cc.fill->mix) rho += m.fraction * m.density;
        particles = cc.fill->target / rho / per_particle;
      }
    }
    if (cc.inflow) {
      double per_kg = 0.0;  // particles per kg of the fed mixture: sum of w_k / m_k
      for (const auto& m : cc.inflow->mix)
        per_kg += m.fraction / core::sphere_mass(0.5 * m.diameter, m.density);
      particles = cc.inflow->rate * cc.inflow->duration * per_kg;
      out += fmt::format("inflow: {} kg/s at s = {} m for {} s: about {:.0f} particles\n",
                         cc.inflow->rate, cc.inflow->position, cc.inflow->duration, particles);
    }
    if (cc.roughness)
      out += fmt::format("roughness: spheres of {} m at coverage {} ({})\n", cc.roughness->diameter,
                         cc.roughness->coverage, cc.roughness->regular ? "regular" : "random");
  }
  // Settling is not counted; the flow is counted as if every particle stayed to the end.
  const double ps = steps * particles;
  out += fmt::format(
      "\nestimated cost: {:.3g} particle-steps, about {:.3g} s on one core at "
      "{:.2g} particle-steps/s\n",
      ps, ps / kEstimateParticleStepsPerSecond, kEstimateParticleStepsPerSecond);
  for (const std::string& w : c.warnings) out += fmt::format("warning: {}\n", w);
  return out;
}

}  // namespace talus::run
