#include "talus/sim/chute_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/insert/inflow.hpp"
#include "talus/insert/random_fill.hpp"
#include "talus/insert/roughness.hpp"
#include "talus/io/progress.hpp"
#include "talus/measure/fill_depth.hpp"

namespace talus::sim {

namespace {

// Random loose packing aimed at when placing the fill (it then collapses and settles), and
// the solid fraction of the level-surface bed volume assumed for the first estimate of the
// material needed. A random close packing is about 0.6, but the settled surface is not quite
// level: with 0.6 the paper's chute reached f = 0.423 for 0.4 (and a small chute the same),
// and since the bed volume grows as h^2.5, 0.55 aims at the target.
constexpr double kLooseFraction = 0.25;
constexpr double kSettledFraction = 0.55;

double rms_speed(const Simulation& s) {
  const auto& p = s.particles();
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    sum += core::norm2(p.v[i]);
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

Simulation empty_chute(const io::Case& c, const geometry::Chute& chute, std::size_t& roughness) {
  Simulation s(c.table, chute.walls(), c.settings);
  roughness = 0;
  if (c.chute->roughness) {
    for (const auto& p : insert::roughness_spheres(chute, *c.chute->roughness)) {
      s.add_particle(p);
      ++roughness;
    }
  }
  return s;
}

double solid_volume(const std::vector<insert::MixSpecies>& mix, const std::vector<std::size_t>& n) {
  double v = 0.0;
  for (std::size_t k = 0; k < mix.size(); ++k)
    v += static_cast<double>(n[k]) * core::sphere_volume(0.5 * mix[k].diameter);
  return v;
}

// Places the fill loosely against the gate, over as much of the reservoir as it needs: a
// stretch holding it at a loose packing, widened towards the upper end while it does not fit.
void place_fill(Simulation& s, const geometry::Chute& chute, const FillSpec& fill,
                const std::vector<std::size_t>& counts, core::Rng& rng) {
  const auto& c = *chute.spec().section;
  const double gate = chute.spec().gate;
  double d_max = 0.0;
  for (const auto& m : fill.mix) d_max = std::max(d_max, m.diameter);
  const double volume = solid_volume(fill.mix, counts);
  double reach = std::min(gate - d_max, volume / (kLooseFraction * c.area_below(c.depth())));
  for (;;) {
    insert::Region region;
    region.lo = {gate - reach - 0.5 * d_max, -c.half_width(c.depth()), 0.0};
    region.hi = {gate - 0.5 * d_max, c.half_width(c.depth()), c.depth()};
    region.contains = [&](const core::Vec3& x, double r) {
      return x.x > r && c.contains(x.y, x.z - chute.spec().base->elevation(x.x), r);
    };
    try {
      for (const auto& p : insert::random_fill(fill.mix, counts, region, s.particles(), rng))
        s.add_particle(p);
      return;
    } catch (const insert::FillError&) {
      if (reach >= gate - d_max) throw;
      reach = std::min(gate - d_max, 1.5 * reach);
    }
  }
}

}  // namespace

double bed_volume(const geometry::Chute& chute, double fraction) {
  const auto& c = *chute.spec().section;
  const double gate = chute.spec().gate, h_gate = fraction * c.depth();
  const double tan_t = std::tan(chute.spec().inclination_deg * core::kPi / 180.0);
  // Level surface: the depth falls by tan(theta) per metre upstream of the gate.
  const int n = 400;
  double v = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = gate * (k + 0.5) / n;
    const double h = h_gate - (gate - x) * tan_t;
    if (h > 0.0) v += c.area_below(h) * gate / n;
  }
  return v;
}

ChuteResult run_chute(const io::Case& c, const ChuteRunOptions& options) {
  const ChuteCase& cc = *c.chute;
  const geometry::Chute chute(cc.chute);
  const std::size_t n_species = c.species.size();
  ChuteResult out;

  std::optional<Simulation> sim;
  std::unique_ptr<insert::ExitRemoval> exit;
  std::size_t roughness = 0;
  std::vector<Observer*> observers(options.observers.begin(), options.observers.end());

  if (cc.fill) {
    const FillSpec& fill = *cc.fill;
    core::Rng rng(fill.seed);
    std::vector<std::size_t> counts;
    double volume = 0.0;
    if (fill.mode == FillSpec::Mode::kFraction) {
      volume = kSettledFraction * bed_volume(chute, fill.target);
      out.fill.target_fraction = fill.target;
    }
    for (int attempt = 1;; ++attempt) {
      switch (fill.mode) {
        case FillSpec::Mode::kFraction:
          counts = insert::counts_for_volume(fill.mix, volume);
          break;
        case FillSpec::Mode::kMass:
          counts = insert::counts_for_mass(fill.mix, fill.target);
          break;
        case FillSpec::Mode::kCount:
          counts = insert::counts_for_total(fill.mix, static_cast<std::size_t>(fill.target));
          break;
      }
      sim.emplace(empty_chute(c, chute, roughness));
      try {
        place_fill(*sim, chute, fill, counts, rng);
      } catch (const insert::FillError& e) {
        throw core::InputError(
            "fill", 0,
            fmt::format("{}: [fill] does not fit behind the gate at s = {} m: {}", c.file,
                        chute.spec().gate, e.what()));
      }
      exit = std::make_unique<insert::ExitRemoval>(chute);
      Updater* updaters[] = {exit.get()};
      std::unique_ptr<io::ProgressLine> progress;
      std::vector<Observer*> settle_obs = observers;
      if (options.progress) {
        progress = std::make_unique<io::ProgressLine>(
            fmt::format("settling (fill {})", attempt), 0.0,
            fill.settle_time > 0 ? fill.settle_time : fill.max_settle_time, stderr);
        settle_obs.push_back(progress.get());
      }
      const double t_end = fill.settle_time > 0.0 ? fill.settle_time : fill.max_settle_time;
      double next_check = 0.05;
      Loop loop{updaters, settle_obs, {}, false};
      if (fill.settle_time <= 0.0) {
        loop.done = [&](const Simulation& s) {
          if (s.time() < next_check) return false;
          next_check += 0.01;
          return rms_speed(s) < fill.rest_speed;
        };
      }
      out.settle += run_until(*sim, t_end, loop);
      if (progress) progress->finish(*sim);
      out.fill.settle_time = sim->time();
      out.fill.settled = fill.settle_time > 0.0 || rms_speed(*sim) < fill.rest_speed;
      out.fill.achieved_fraction = measure::fill_fraction_at_gate(sim->particles(), chute);
      out.fill.attempts = attempt;
      if (out.settle.interrupted) break;
      // Refill only from a bed judged at rest: a fixed settling time may end before the bed
      // has collapsed, and its depth then says nothing about the material needed.
      const bool at_rest = fill.settle_time <= 0.0 && out.fill.settled;
      if (fill.mode != FillSpec::Mode::kFraction || attempt >= fill.max_attempts || !at_rest ||
          std::fabs(out.fill.achieved_fraction - fill.target) <= fill.tolerance)
        break;
      // The bed keeps its shape closely enough that scaling by the bed volume converges; the
      // step is bounded so that one odd measurement cannot run away.
      volume *= std::clamp(bed_volume(chute, fill.target) /
                               std::max(1e-12, bed_volume(chute, out.fill.achieved_fraction)),
                           0.5, 2.0);
    }
    out.fill.count = 0;
    for (std::size_t k = 0; k < fill.mix.size(); ++k) {
      out.fill.count += counts[k];
      out.fill.mass += static_cast<double>(counts[k]) *
                       core::sphere_mass(0.5 * fill.mix[k].diameter, fill.mix[k].density);
    }
    out.fill.phi_bar = insert::volume_fraction(fill.mix, counts, cc.small_mix);
    out.particles.inserted = out.fill.count;
    sim->deactivate_wall(geometry::Chute::kGateWall);
  } else {
    sim.emplace(empty_chute(c, chute, roughness));
    exit = std::make_unique<insert::ExitRemoval>(chute);
  }

  // t = 0: the gate opens (or the inflow starts).
  out.release_time = sim->time();
  exit->set_release_time(out.release_time);
  for (const MonitorSpec& m : cc.monitors)
    out.monitors.emplace_back(m, n_species, cc.small_species);
  for (auto& m : out.monitors) m.set_release_time(out.release_time);

  std::unique_ptr<insert::Inflow> inflow;
  std::vector<Updater*> updaters;
  if (cc.inflow) {
    inflow = std::make_unique<insert::Inflow>(chute, *cc.inflow);
    updaters.push_back(inflow.get());
  }
  updaters.push_back(exit.get());
  std::vector<Observer*> flow_obs = observers;
  for (auto& m : out.monitors) flow_obs.push_back(&m);
  std::unique_ptr<io::ProgressLine> progress;
  if (options.progress) {
    progress = std::make_unique<io::ProgressLine>("flow", out.release_time,
                                                  out.release_time + c.end_time, stderr);
    flow_obs.push_back(progress.get());
  }
  Loop loop{updaters, flow_obs, {}, true};
  auto empty = [&](const Simulation& s) {
    if (inflow && !inflow->finished(s.time() - out.release_time)) return false;
    const std::size_t inserted = inflow ? inflow->inserted() : out.particles.inserted;
    const std::size_t left = s.particles().mobile_count() - exit->pending();
    return static_cast<double>(left) <=
           cc.collection.empty_fraction * static_cast<double>(inserted);
  };
  if (cc.collection.stop_when_empty) loop.done = empty;
  // Stopped while settling: no flow; the files say what there is.
  if (!out.settle.interrupted) out.flow = run_until(*sim, out.release_time + c.end_time, loop);
  out.interrupted = out.settle.interrupted || out.flow.interrupted;
  out.flow_time = sim->time() - out.release_time;

  out.records = exit->records();
  out.escapes = exit->escapes();
  if (inflow) {
    out.particles.inserted = inflow->inserted();
    out.inflow_mass = inflow->inserted_mass();
  }
  out.particles.roughness_spheres = roughness;
  out.particles.in_chute = sim->particles().mobile_count() - exit->pending();
  out.particles.collected = out.records.size();
  out.particles.escaped = out.escapes.size();
  for (const auto& e : out.escapes) {
    out.particles.escaped_through_wall += e.place == geometry::Place::kThroughWall;
    out.particles.escaped_over_rim += e.place == geometry::Place::kOverRim;
    out.particles.escaped_behind_upper_end += e.place == geometry::Place::kBehindUpperEnd;
  }
  out.emptied = empty(*sim);

  double phi_bar = out.fill.phi_bar;
  if (inflow) {
    // The mixture as fed: the small species' share of the inserted volume.
    phi_bar = insert::volume_fraction(cc.inflow->mix, inflow->inserted_counts(), cc.small_mix);
    out.fill.phi_bar = phi_bar;
  }
  out.layers = measure::collect(out.records, chute, cc.collection, CollectionSpec::Method::kLayers,
                                n_species, cc.small_species, phi_bar);
  out.ballistic =
      measure::collect(out.records, chute, cc.collection, CollectionSpec::Method::kBallistic,
                       n_species, cc.small_species, phi_bar);
  out.max_overlap_ratio = sim->max_overlap_ratio();
  out.phase_times = sim->phase_times();
  out.neighbor_builds = sim->neighbor_builds();
  return out;
}

}  // namespace talus::sim
