#include "talus/run/check_report.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <map>
#include <optional>

#include "talus/chute/chute_run.hpp"
#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/core/memory.hpp"
#include "talus/run/bead_flow.hpp"
#include "talus/run/run_case.hpp"

namespace talus::run {

namespace {

// The species table, with each species' count: the case's particles, or the fill as placed.
std::string species_table(const config::Case& c, const config::TimingReport& t,
                          const std::map<std::size_t, std::size_t>* placed) {
  const double dt = c.settings.time_step;
  std::string out =
      fmt::format("\n{:<18} {:>10} {:>8} {:>12} {:>9} {:>14} {:>14}\n", "species", "diameter/m",
                  "count", "T_Rayleigh/s", "dt/T_R", "t_contact/s", "steps/contact");
  for (std::size_t k = 0; k < t.species.size(); ++k) {
    const config::SpeciesTiming& s = t.species[k];
    std::size_t count = s.count;
    if (placed) {
      const auto it = placed->find(k);
      count += it == placed->end() ? 0 : it->second;
    }
    out += fmt::format("{:<18} {:>10.4g} {:>8} {:>12.4g} {:>9.3f} {:>14.4g} {:>14.1f}\n", s.label,
                       s.diameter, count, s.rayleigh_time, dt / s.rayleigh_time, s.contact_time,
                       s.contact_time / dt);
  }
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
  return out;
}

// Particle-steps per second over the first steps of `sim` (at most `steps`, or half a second
// of wall time), on one thread; nullopt when it has no particle that moves, or when a step
// fails (its message then in `failure`).
std::optional<double> measured_speed(engine::Simulation& sim, int steps, std::string& failure) {
  if (sim.particles().mobile_count() == 0) return std::nullopt;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  double particle_steps = 0.0, wall = 0.0;
  try {
    sim.step();  // the first builds the lists: not what a step costs
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps && wall < 0.5; ++k) {
      particle_steps += static_cast<double>(sim.particles().mobile_count());
      sim.step();
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  } catch (const core::SimulationError& e) {
    failure = e.what();
  }
  omp_set_num_threads(threads);
  if (!failure.empty() || wall <= 0.0) return std::nullopt;
  return particle_steps / wall;
}

// Particle-steps per second of a dense bed of the case's beads (diameter d, `material`): a
// periodic 12 x 12 x 12 lattice pressed 1 % together, every bead touching six, with the
// case's contact law, time step and skin. A chute's fill starts loose and contact-free, so
// timing it would promise a settled bed's and a flow's steps several times too fast.
std::optional<double> dense_bed_speed(const config::Case& c, double d, std::uint16_t material,
                                      std::string& failure) {
  constexpr int kSide = 12;
  const double a = 0.99 * d;
  engine::Settings s = c.settings;
  s.gravity = {};
  s.domain_lo = s.domain_hi = {};
  s.box.periodic = {true, true, true};
  s.box.lo = {};
  s.box.hi = {kSide * a, kSide * a, kSide * a};
  engine::Simulation sim(c.table, {}, s);
  for (int i = 0; i < kSide; ++i)
    for (int j = 0; j < kSide; ++j)
      for (int k = 0; k < kSide; ++k)
        sim.add_particle(
            {0, material, 0.5 * d, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, {}, {}});
  return measured_speed(sim, 200, failure);
}

struct ChuteLines {
  std::string text;
  double particles = 0.0;  // at the start of the flow
  std::optional<engine::Simulation> fill;
  std::map<std::size_t, std::size_t> placed;  // by species
};

ChuteLines chute_lines(const config::Case& c) {
  const auto& cc = *c.chute;
  ChuteLines r;
  const auto& section = *cc.chute.section;
  r.text = fmt::format(
      "\nchute: {} {} m at {} degrees, {} cross-section {}, {} base{}\n",
      cc.chute.periodic ? "periodic, period" : "length", cc.chute.length, cc.chute.inclination_deg,
      section.shape(),
      section.is_flat() ? fmt::format("{} m wide (periodic across)", 2.0 * section.half_width(0.0))
                        : fmt::format("{} m deep", section.depth()),
      cc.chute.base->kind(),
      cc.chute.gate > 0 ? fmt::format(", gate at s = {} m", cc.chute.gate) : "");
  if (cc.fill) {
    std::vector<std::size_t> counts;
    r.fill.emplace(chute::first_fill(c.chute_input(), counts));
    double mass = 0.0;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      const auto& m = cc.fill->mix[k];
      r.particles += static_cast<double>(counts[k]);
      mass += static_cast<double>(counts[k]) * core::sphere_mass(0.5 * m.diameter, m.density);
      r.placed[m.species] += counts[k];
    }
    if (cc.roughness)
      r.placed[cc.roughness->species] +=
          r.fill->particles().size() - r.fill->particles().mobile_count();
    std::string aim;
    if (cc.chute.periodic && cc.fill->mode == chute::FillSpec::Mode::kDepth)
      aim = fmt::format(" (for a settled depth of {} m at a packing of 0.58)", cc.fill->target);
    else if (cc.chute.periodic && cc.fill->mode == chute::FillSpec::Mode::kFraction)
      aim = fmt::format(" (for a settled depth of f = {} of the section at a packing of 0.58)",
                        cc.fill->target);
    else if (cc.fill->mode == chute::FillSpec::Mode::kFraction)
      aim = fmt::format(" (for f = {} at the gate, assuming a settled packing of 0.55)",
                        cc.fill->target);
    r.text += fmt::format(
        "fill: {:.0f} particles ({:.3g} kg) placed {}, as the run's first attempt "
        "places them{}\n",
        r.particles, mass, cc.chute.periodic ? "over the period" : "behind the gate", aim);
  }
  if (cc.inflow) {
    double per_kg = 0.0;  // particles per kg of the fed mixture: sum of w_k / m_k
    for (const auto& m : cc.inflow->mix)
      per_kg += m.fraction / core::sphere_mass(0.5 * m.diameter, m.density);
    r.particles = cc.inflow->rate * cc.inflow->duration * per_kg;
    r.text += fmt::format("inflow: {} kg/s at s = {} m for {} s: about {:.0f} particles\n",
                          cc.inflow->rate, cc.inflow->position, cc.inflow->duration, r.particles);
  }
  if (cc.roughness)
    r.text +=
        fmt::format("roughness: spheres of {} m at coverage {} ({})\n", cc.roughness->diameter,
                    cc.roughness->coverage, cc.roughness->regular ? "regular" : "random");
  return r;
}

// An insertion after the start, told in `out`: the beads it is to insert (counted for the
// memory and the cost as if all stayed).
double later_insert(const insert::InsertSpec& s, std::string_view when, std::string& out) {
  const bool rate = s.amount == insert::InsertSpec::Amount::kRate;
  const double beads = s.planned_beads();
  const double mass = s.amount == insert::InsertSpec::Amount::kCount ? 0.0 : s.planned_mass();
  out += fmt::format(
      "{}: {} from t = {:.4g} s{}: about {:.0f} beads{}\n", s.key,
      rate ? fmt::format("{:.4g} kg/s to t = {:.4g} s", s.target, s.stop) : std::string("at once"),
      s.start, when, beads, mass > 0.0 ? fmt::format(", {:.4g} kg", mass) : std::string());
  return beads;
}

std::string periodic_line(const neighbor::PeriodicBox& box) {
  if (!box.any()) return "";
  std::string axes, extent;
  for (int a = 0; a < 3; ++a) {
    if (!box.periodic[a]) continue;
    axes += fmt::format("{}{}", axes.empty() ? "" : ", ", "xyz"[a]);
    extent += fmt::format("{}{} in [{:.4g}, {:.4g}] m", extent.empty() ? "" : "; ", "xyz"[a],
                          box.lo[a], box.hi[a]);
  }
  return fmt::format("periodic along {}: {}\n", axes, extent);
}

}  // namespace

std::string check_report(const config::Case& c) {
  const config::TimingReport t = config::analyse_timing(c);
  const double dt = c.settings.time_step;
  const double steps = std::ceil(c.end_time / dt - 0.5);
  std::string out = fmt::format("{}: valid\n", c.file);
  out += fmt::format(
      "time step {:.4g} s, end time {:.4g} s: {} steps\n", dt, c.end_time,
      steps < config::kWarnSteps ? fmt::format("{:.0f}", steps) : fmt::format("{:.3g}", steps));
  std::size_t fixed = 0;
  for (const auto& p : c.particles) fixed += p.fixed;
  if (!c.chute || !c.particles.empty())
    out += fmt::format("{} particles{}, ", c.particles.size(),
                       fixed ? fmt::format(" ({} fixed)", fixed) : "");
  out += fmt::format("{} walls, neighbour skin {:.4g} m\n", c.walls.size(), c.settings.skin);
  out += periodic_line(c.settings.box);
  std::optional<ChuteLines> chute;
  if (c.chute) chute.emplace(chute_lines(c));
  // A plain case's insertions at the start placed as the run will (one that does not fit is
  // refused here as by the run), their beads counted in the table.
  std::optional<engine::Simulation> sim;
  std::optional<BeadFlow> flow;
  std::map<std::size_t, std::size_t> inserted;
  if (!chute) {
    sim.emplace(build_simulation(c));
    flow.emplace(c);
    flow->start(*sim);
    for (std::size_t i = c.particles.size(); i < sim->particles().size(); ++i)
      ++inserted[sim->particles().species[i]];
  }
  if (!t.species.empty()) out += species_table(c, t, chute ? &chute->placed : &inserted);
  if (chute) out += chute->text;

  double particles = chute ? chute->particles : static_cast<double>(c.particles.size());
  // The cost: timed on the case's own start where it has particles (the fill as placed), the
  // flow counted as if every particle stayed to the end; settling is not counted.
  std::optional<double> speed;
  std::string failure;
  const char* how = "timed over the first steps of this case";
  if (chute) {
    for (const insert::InsertSpec& in : c.inserts)
      particles += later_insert(in, " after the release", out);
    const auto& mix = c.chute->fill ? c.chute->fill->mix : c.chute->inflow->mix;
    speed = dense_bed_speed(c, mix.front().diameter, mix.front().material, failure);
    how = "timed on a dense bed of its beads; a dilute flow steps faster";
  } else {
    if (!c.inserts.empty())
      out += fmt::format("inserted at the start: {} beads ({} [[insert]] entries), {} outlets\n",
                         flow->inserted(), c.inserts.size(), c.outlets.size());
    particles = static_cast<double>(sim->particles().size());
    for (const auto& in : flow->inserts) {
      if (!in->finished()) particles += later_insert(in->spec(), "", out);
    }
    speed = measured_speed(*sim, 300, failure);
  }
  out += fmt::format("\nmemory: about {:.3g} MB for {:.0f} particles ({:.3g} GB available)\n",
                     core::estimated_memory(particles) / 1e6, particles,
                     core::available_memory() / 1e9);
  const double rate = speed.value_or(kEstimateParticleStepsPerSecond);
  const double ps = steps * particles;
  out += fmt::format(
      "estimated cost: {:.3g} particle-steps, about {:.3g} s on one thread at {:.2g} "
      "particle-steps/s ({})\n",
      ps, ps / rate, rate, speed ? how : "assumed: nothing to time");
  if (!failure.empty())
    out += fmt::format("warning: the first steps, timed for this estimate, failed: {}\n", failure);
  for (const std::string& w : c.warnings) out += fmt::format("warning: {}\n", w);
  return out;
}

}  // namespace talus::run
