#include "talus/chute/chute_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "talus/chute/fill_depth.hpp"
#include "talus/chute/flow_regime.hpp"
#include "talus/chute/inflow.hpp"
#include "talus/chute/roughness.hpp"
#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/core/memory.hpp"
#include "talus/insert/random_fill.hpp"
#include "talus/output/progress.hpp"

namespace talus::chute {

namespace {

// Random loose packing aimed at when placing the fill (it then collapses and settles), and
// the solid fraction of the level-surface bed volume assumed for the first estimate of the
// material needed. A random close packing is about 0.6, but the settled surface is not quite
// level: with 0.6 the paper's chute reached f = 0.423 for 0.4 (and a small chute the same),
// and since the bed volume grows as h^2.5, 0.55 aims at the target.
constexpr double kLooseFraction = 0.25;
constexpr double kSettledFraction = 0.55;
// The solid fraction of a periodic bed at rest on a rough base, for the material a settled
// depth needs: random close packing (0.64) lowered by the loose layers at the base and the
// surface (Silbert et al. 2001 measure 0.58 to 0.6 in the bulk of dense inclined flows).
constexpr double kPeriodicPacking = 0.58;

// Over every rank of a split run (each must ask at the same step).
double rms_speed(const engine::Simulation& s) {
  const auto& p = s.particles();
  double sums[2] = {0.0, 0.0};  // of the squared speeds, and the beads
  for (std::size_t i = 0; i < s.owned_count(); ++i) {
    if (p.is_fixed(i)) continue;
    sums[0] += core::norm2(s.velocity(i));
    sums[1] += 1.0;
  }
  s.sum_over_ranks(sums);
  return sums[1] > 0.0 ? std::sqrt(sums[0] / sums[1]) : 0.0;
}

// Every rank's moving beads, on every rank of a split run, for a measurement of the whole bed
// (each rank must ask at the same step); the simulation's own store in one that is not split.
template <class F>
auto with_all_beads(const engine::Simulation& s, F&& f) {
  if (!s.domain()) return f(s.particles());
  return f(s.gather_particles(
      [](const state::ParticleStore& p, std::size_t i) { return !p.is_fixed(i); }));
}

engine::Simulation empty_chute(const ChuteInput& c, const geometry::Chute& chute,
                               std::size_t& roughness) {
  engine::Simulation s(c.table, chute.walls(), c.settings);
  roughness = 0;
  if (!c.chute.roughness) return s;
  try {
    for (const auto& p : roughness_spheres(chute, *c.chute.roughness)) {
      s.add_particle(p);
      ++roughness;
    }
  } catch (const insert::FillError& e) {
    throw core::InputError(
        "chute.roughness.coverage", 0,
        fmt::format("{}: chute.roughness.coverage: {}: random placement jams below 0.547, and "
                    "sooner on a small wall; lower the coverage or use pattern = \"regular\" "
                    "(up to {:.3f})",
                    c.file, e.what(), core::kPi / 4.0));
  }
  return s;
}

double solid_volume(const std::vector<insert::MixSpecies>& mix, const std::vector<std::size_t>& n) {
  double v = 0.0;
  for (std::size_t k = 0; k < mix.size(); ++k)
    v += static_cast<double>(n[k]) * insert::bead_volume(mix[k]);
  return v;
}

// The height above the section's lowest point below which a region holds `area` (m^2 of
// bulk per metre of chute): the section itself and, above its rim, the column over the rim.
double height_holding(const geometry::CrossSection& c, double area) {
  const double rim = c.half_width(c.depth());
  const auto holds = [&](double h) {
    return c.area_below(std::min(h, c.depth())) + std::max(0.0, h - c.depth()) * 2.0 * rim;
  };
  double lo = 0.0, hi = 1e-3;
  while (holds(hi) < area) hi *= 2.0;
  for (int k = 0; k < 60; ++k) (holds(0.5 * (lo + hi)) < area ? lo : hi) = 0.5 * (lo + hi);
  return hi;
}

// Places a periodic chute's fill loosely over the whole period, from the base up to the
// height that holds it at a loose packing, raised while it does not fit. Each sphere keeps a
// roughness sphere's radius and its own from the seams, so that no two overlap through them.
void place_periodic_fill(engine::Simulation& s, const geometry::Chute& chute, const FillSpec& fill,
                         const std::vector<std::size_t>& counts, double rough_radius,
                         core::Rng& rng) {
  const auto& c = *chute.spec().section;
  const double length = chute.spec().length, rim = c.half_width(c.depth());
  double height = height_holding(c, solid_volume(fill.mix, counts) / (kLooseFraction * length));
  insert::Region region;
  region.contains = [&](const core::Vec3& x, double r) {
    const double seam = r + rough_radius, n = x.z - chute.spec().base->elevation(x.x);
    if (x.x < seam || x.x > length - seam) return false;
    if (c.is_flat() && std::fabs(x.y) > rim - seam) return false;
    return n <= c.depth() - r ? c.contains(x.y, n, r) : std::fabs(x.y) <= rim - r;
  };
  for (int attempt = 0;; ++attempt) {
    region.lo = {0.0, -rim, 0.0};
    region.hi = {length, rim, height};
    try {
      for (const auto& p : insert::random_fill(fill.mix, counts, region, s.particles(), rng))
        s.add_particle(p);
      return;
    } catch (const insert::FillError&) {
      if (attempt == 5) throw;
      height *= 1.25;
    }
  }
}

// Places the fill loosely against the gate, over as much of the reservoir as it needs: a
// stretch holding it at a loose packing, widened towards the upper end while it does not fit.
void place_fill(engine::Simulation& s, const geometry::Chute& chute, const FillSpec& fill,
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

// The counts of a fill attempt aiming at a solid `volume` (the fraction and depth modes'; the
// others name their counts or mass).
std::vector<std::size_t> fill_counts(const FillSpec& fill, double volume) {
  switch (fill.mode) {
    case FillSpec::Mode::kFraction:
    case FillSpec::Mode::kDepth:
      return insert::counts_for_volume(fill.mix, volume);
    case FillSpec::Mode::kMass:
      return insert::counts_for_mass(fill.mix, fill.target);
    case FillSpec::Mode::kCount:
      break;
  }
  return insert::counts_for_total(fill.mix, static_cast<std::size_t>(fill.target));
}

// Places an attempt's fill; InputError when it does not fit, or would not fit in memory.
void place_or_refuse(engine::Simulation& s, const ChuteInput& c, const geometry::Chute& chute,
                     const std::vector<std::size_t>& counts, core::Rng& rng) {
  double n = 0.0;
  for (std::size_t k : counts) n += static_cast<double>(k);
  const double need = core::estimated_memory(n), have = core::available_memory();
  if (have > 0.0 && need > have)
    throw core::InputError(
        "fill", 0,
        fmt::format("{}: [fill] of {:.3g} particles needs about {:.3g} GB of memory; this machine "
                    "has {:.3g} GB available",
                    c.file, n, need / 1e9, have / 1e9));
  try {
    if (chute.spec().periodic) {
      place_periodic_fill(s, chute, *c.chute.fill, counts,
                          c.chute.roughness ? 0.5 * c.chute.roughness->diameter : 0.0, rng);
    } else {
      place_fill(s, chute, *c.chute.fill, counts, rng);
    }
  } catch (const insert::FillError& e) {
    throw core::InputError(
        "fill", 0,
        chute.spec().periodic
            ? fmt::format("{}: [fill] does not fit in the periodic chute: {}", c.file, e.what())
            : fmt::format("{}: [fill] does not fit behind the gate at s = {} m: {}", c.file,
                          chute.spec().gate, e.what()));
  }
}

}  // namespace

double periodic_fill_volume(const ChuteCase& cc) {
  const geometry::ChuteSpec& spec = cc.chute;
  const FillSpec& fill = *cc.fill;
  const double depth =
      fill.mode == FillSpec::Mode::kFraction ? fill.target * spec.section->depth() : fill.target;
  // Less the roughness spheres' halves above the wall the bed covers: coverage times (2/3) r
  // of solid per unit of wall area.
  const double rough = cc.roughness ? cc.roughness->coverage * cc.roughness->diameter / 3.0 *
                                          spec.section->perimeter_below(depth)
                                    : 0.0;
  return std::max(0.0, (kPeriodicPacking * spec.section->area_below(depth) - rough) * spec.length);
}

// The fill's solid volume aimed at first: a gated fill's from the bed behind the gate, a
// periodic one's from its depth; 0 where the fill names its mass or count.
double first_fill_volume(const ChuteCase& cc, const geometry::Chute& chute) {
  const FillSpec& fill = *cc.fill;
  if (fill.mode != FillSpec::Mode::kFraction && fill.mode != FillSpec::Mode::kDepth) return 0.0;
  if (cc.chute.periodic) return periodic_fill_volume(cc);
  return kSettledFraction * bed_volume(chute, fill.target);
}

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

namespace {

// The experiment as a sequence of stages (fill attempts with settling, then the flow), its
// state held here so that a checkpoint can save it and a resumed run pick it up mid-stage.
class ChuteRun {
 public:
  ChuteRun(const ChuteInput& c, const ChuteRunOptions& options)
      : c_(c),
        cc_(c.chute),
        chute_(cc_.chute),
        opt_(options),
        writers_(options.observers.begin(), options.observers.end()),
        rng_(cc_.fill ? cc_.fill->seed : 0) {}

  ChuteResult run();

 private:
  enum class Stage : std::uint8_t { kSettle, kFlow };

  void start_attempt();
  bool settle();  // settles the current fill; true when it must be filled again
  void measure_fill();
  // beads: the fill is in the simulation as placed (not a restored run, whose beads have
  // moved on: its fill's figures are the saved ones).
  void finish_fill(bool beads = true);
  void start_flow(double release_time);
  void flow();
  ChuteResult result();
  std::uint64_t save(core::ArchiveWriter& out, const engine::RunResult& so_far) const;
  void restore(std::string_view state);
  // Whether the chute has emptied, and the beads still in it, not past the exit (over every
  // rank of a split run: each must ask at the same step).
  bool empty(const engine::Simulation& s) const;
  std::size_t in_chute(const engine::Simulation& s) const;
  std::size_t fed_count() const {
    std::size_t n = 0;
    for (const auto& f : feeds_)
      for (const insert::Inserted& k : f->inserted()) n += k.count;
    return n;
  }
  // The observers a checkpoint keeps, by name: the writers and, once the flow has started,
  // the section monitors (the progress line keeps nothing).
  std::vector<engine::Observer*> checkpointed_observers() {
    std::vector<engine::Observer*> v = writers_;
    for (auto& m : out_.monitors) v.push_back(&m);
    for (auto& m : regime_) v.push_back(&m);
    return v;
  }
  engine::Loop loop(std::span<engine::Updater* const> updaters,
                    std::span<engine::Observer* const> observers, bool finish) {
    engine::Loop l{updaters, observers, {}, finish, opt_.checkpoint};
    return l;
  }

  // Where the regime is read: the whole period, or the midpoint and the exit.
  std::vector<std::string> regime_places() const {
    if (chute_.spec().periodic) return {"bed"};
    return {"midpoint", "exit"};
  }

  const ChuteInput& c_;
  const ChuteCase& cc_;
  const geometry::Chute chute_;
  ChuteRunOptions opt_;
  std::vector<engine::Observer*> writers_;  // opt_.observers
  ChuteResult out_;
  Stage stage_ = Stage::kSettle;
  std::optional<engine::Simulation> sim_;
  std::unique_ptr<ExitRemoval> exit_;
  // The insertions during the flow: the inflow first, if any, then the [[insert]] entries.
  std::vector<std::shared_ptr<insert::Insertion>> feeds_;
  std::vector<SectionMonitor> regime_;  // the slabs the regime is read in
  std::size_t roughness_ = 0;
  // The fill: attempt number, solid volume aimed at, particle counts, the settling test's
  // next time, and the placement's random stream.
  int attempt_ = 0;
  double volume_ = 0.0;
  std::vector<std::size_t> counts_;
  double next_check_ = 0.0;
  core::Rng rng_;
};

void ChuteRun::start_attempt() {
  counts_ = fill_counts(*cc_.fill, volume_);
  sim_.emplace(empty_chute(c_, chute_, roughness_));
  if (chute_.spec().periodic) sim_->set_gravity(chute_.normal_gravity());
  place_or_refuse(*sim_, c_, chute_, counts_, rng_);
  // Every rank has placed the same fill, from the same random stream. Slabs along s, where
  // the flow spreads: the fill's extent across may be larger at first, but not for long.
  if (opt_.comm && opt_.comm->size() > 1) sim_->split_over(*opt_.comm, 0);
  exit_ = std::make_unique<ExitRemoval>(chute_);
  next_check_ = 0.05;
}

bool ChuteRun::settle() {
  const FillSpec& fill = *cc_.fill;
  engine::Updater* updaters[] = {exit_.get()};
  std::unique_ptr<output::ProgressLine> progress;
  std::vector<engine::Observer*> observers = writers_;
  const double t_end = fill.settle_time > 0.0 ? fill.settle_time : fill.max_settle_time;
  if (opt_.progress) {
    progress = std::make_unique<output::ProgressLine>(fmt::format("settling (fill {})", attempt_),
                                                      0.0, t_end, stderr);
    observers.push_back(progress.get());
  }
  engine::Loop l = loop(updaters, observers, false);
  if (fill.settle_time <= 0.0) {
    l.done = [&](const engine::Simulation& s) {
      if (s.time() < next_check_) return false;
      next_check_ += 0.01;
      return rms_speed(s) < fill.rest_speed;
    };
  }
  out_.settle += engine::run_until(*sim_, t_end, l);
  if (progress) progress->finish(*sim_);
  out_.fill.settle_time = sim_->time();
  out_.fill.settled = fill.settle_time > 0.0 || rms_speed(*sim_) < fill.rest_speed;
  measure_fill();
  out_.fill.attempts = attempt_;
  if (out_.settle.interrupted || chute_.spec().periodic) return false;
  // Refill only from a bed judged at rest: a fixed settling time may end before the bed
  // has collapsed, and its depth then says nothing about the material needed.
  const bool at_rest = fill.settle_time <= 0.0 && out_.fill.settled;
  if (fill.mode != FillSpec::Mode::kFraction || attempt_ >= fill.max_attempts || !at_rest ||
      std::fabs(out_.fill.achieved_fraction - fill.target) <= fill.tolerance)
    return false;
  // The bed keeps its shape closely enough that scaling by the bed volume converges; the
  // step is bounded so that one odd measurement cannot run away.
  volume_ *= std::clamp(bed_volume(chute_, fill.target) /
                            std::max(1e-12, bed_volume(chute_, out_.fill.achieved_fraction)),
                        0.5, 2.0);
  return true;
}

// The depth the fill reached: at the gate, or over the whole period.
void ChuteRun::measure_fill() {
  const auto& section = *chute_.spec().section;
  if (chute_.spec().periodic) {
    out_.fill.achieved_depth = with_all_beads(
        *sim_, [&](const state::ParticleStore& p) { return bed_surface_height(p, chute_); });
    out_.fill.achieved_fraction =
        section.is_flat() ? 0.0 : out_.fill.achieved_depth / section.depth();
  } else {
    out_.fill.achieved_fraction = with_all_beads(
        *sim_, [&](const state::ParticleStore& p) { return fill_fraction_at_gate(p, chute_); });
    out_.fill.achieved_depth = out_.fill.achieved_fraction * section.depth();
  }
}

// What was filled in: counts, mass and mixture (also for a run stopped while settling).
void ChuteRun::finish_fill(bool beads) {
  const FillSpec& fill = *cc_.fill;
  out_.fill.count = 0;
  for (std::size_t k = 0; k < fill.mix.size(); ++k) out_.fill.count += counts_[k];
  out_.particles.inserted = out_.fill.count;
  if (!cc_.by_bead()) {
    out_.fill.mass = 0.0;
    for (std::size_t k = 0; k < fill.mix.size(); ++k)
      out_.fill.mass += static_cast<double>(counts_[k]) *
                        core::sphere_mass(0.5 * fill.mix[k].diameter, fill.mix[k].density);
    out_.fill.phi_bar = insert::volume_fraction(fill.mix, counts_, cc_.small_mix);
    out_.fill.volume = solid_volume(fill.mix, counts_);
    return;
  }
  // Bead by bead: the small beads' share of the fill's volume, as placed (a restored run keeps
  // the saved figures: its beads have moved on).
  if (!beads) return;
  const state::ParticleStore& p = sim_->particles();
  double sums[3] = {0.0, 0.0, 0.0};  // small volume, all volume, mass
  for (std::size_t i = 0; i < sim_->owned_count(); ++i) {
    if (p.is_fixed(i)) continue;
    const double v = core::sphere_volume(p.radius[i]);
    sums[1] += v;
    if (cc_.small(p.species[i], 2.0 * p.radius[i])) sums[0] += v;
    sums[2] += p.mass[i];
  }
  sim_->sum_over_ranks(sums);
  out_.fill.mass = sums[2];
  out_.fill.phi_bar = sums[1] > 0.0 ? sums[0] / sums[1] : 0.0;
  out_.fill.volume = sums[1];
}

// t = 0: the gate opens (or the inflow starts).
void ChuteRun::start_flow(double release_time) {
  stage_ = Stage::kFlow;
  out_.release_time = release_time;
  sim_->set_gravity(chute_.gravity());
  exit_->set_release_time(release_time);
  out_.monitors.clear();
  for (std::size_t k = 0; k < cc_.monitors.size(); ++k)
    out_.monitors.emplace_back(chute_, cc_.monitors[k], c_.species.size(), cc_.small,
                               fmt::format("monitor-{}", k));
  regime_.clear();
  for (const std::string& where : regime_places())
    regime_.emplace_back(chute_, regime_slab(chute_, where), c_.species.size(), cc_.small,
                         "regime-" + where);
  for (auto& m : out_.monitors) m.set_release_time(release_time);
  for (auto& m : regime_) m.set_release_time(release_time);
  // Every file of the run counts time from the release (the writers' too).
  for (engine::Observer* o : writers_) o->restart_at(release_time);
  // The feeds' times count from the release; they sum the volume below the case's cut size.
  feeds_.clear();
  auto feed = [&](insert::InsertSpec in) {
    in.start += release_time;
    in.stop += release_time;
    in.cut_size = cc_.small.cut_diameter;
    feeds_.push_back(std::make_shared<insert::Insertion>(std::move(in)));
  };
  if (cc_.inflow) feed(inflow_insertion(chute_, *cc_.inflow));
  for (const insert::InsertSpec& in : c_.inserts) feed(in);
}

void ChuteRun::flow() {
  std::vector<engine::Updater*> updaters;
  for (const auto& f : feeds_) updaters.push_back(f.get());
  updaters.push_back(exit_.get());
  std::vector<engine::Observer*> observers = writers_;
  for (auto& m : out_.monitors) observers.push_back(&m);
  for (auto& m : regime_) observers.push_back(&m);
  std::unique_ptr<output::ProgressLine> progress;
  if (opt_.progress) {
    progress = std::make_unique<output::ProgressLine>("flow", out_.release_time,
                                                      out_.release_time + c_.end_time, stderr);
    observers.push_back(progress.get());
  }
  engine::Loop l = loop(updaters, observers, true);
  const engine::RunResult before = out_.flow;  // what a resumed run had done already
  if (cc_.collection.stop_when_empty && !chute_.spec().periodic)
    l.done = [&](const engine::Simulation& s) { return empty(s); };
  out_.flow = engine::run_until(*sim_, out_.release_time + c_.end_time, l);
  out_.flow += before;
}

ChuteResult ChuteRun::run() {
  if (opt_.resume_state) {
    restore(*opt_.resume_state);
  } else if (cc_.fill) {
    volume_ = first_fill_volume(cc_, chute_);
    if (cc_.fill->mode == FillSpec::Mode::kFraction) out_.fill.target_fraction = cc_.fill->target;
    if (cc_.fill->mode == FillSpec::Mode::kDepth) out_.fill.target_depth = cc_.fill->target;
    attempt_ = 1;
    start_attempt();
  } else {
    sim_.emplace(empty_chute(c_, chute_, roughness_));
    if (opt_.comm && opt_.comm->size() > 1) sim_->split_over(*opt_.comm, 0);
    exit_ = std::make_unique<ExitRemoval>(chute_);
    start_flow(sim_->time());
  }
  if (opt_.checkpoint)
    opt_.checkpoint->set_save([this](core::ArchiveWriter& a, const engine::RunResult& so_far) {
      return save(a, so_far);
    });
  if (stage_ == Stage::kSettle) {
    // A periodic fill flows from its placed state unless the case asks it to settle first.
    while (cc_.fill->settle && settle()) {
      ++attempt_;
      start_attempt();
    }
    if (!cc_.fill->settle) {
      measure_fill();
      out_.fill.attempts = attempt_;
    }
    finish_fill();
    if (!out_.settle.interrupted) {
      if (!chute_.spec().periodic) sim_->deactivate_wall(geometry::Chute::kGateWall);
      start_flow(sim_->time());
    }
  }
  // Stopped while settling: no flow; the files say what there is.
  if (stage_ == Stage::kFlow && !out_.settle.interrupted) flow();
  return result();
}

bool ChuteRun::empty(const engine::Simulation& s) const {
  for (const auto& f : feeds_) {
    if (!f->finished()) return false;
  }
  const std::size_t inserted = out_.fill.count + fed_count();
  return static_cast<double>(in_chute(s)) <=
         cc_.collection.empty_fraction * static_cast<double>(inserted);
}

std::size_t ChuteRun::in_chute(const engine::Simulation& s) const {
  double left = static_cast<double>(s.mobile_count() - exit_->pending());
  s.sum_over_ranks({&left, 1});
  return static_cast<std::size_t>(left);
}

ChuteResult ChuteRun::result() {
  ChuteResult& out = out_;
  const engine::Simulation& sim = *sim_;
  const std::size_t n_species = c_.species.size();
  out.interrupted = out.settle.interrupted || out.flow.interrupted;
  out.flow_time = stage_ == Stage::kFlow ? sim.time() - out.release_time : 0.0;

  ExitRemoval::Gathered exits = exit_->gathered(sim);
  out.records = std::move(exits.records);
  out.escapes = std::move(exits.escapes);
  out.particles.inserted = out.fill.count + fed_count();
  out.feeds.assign(feeds_.begin(), feeds_.end());
  out.particles.roughness_spheres = roughness_;
  out.particles.in_chute = in_chute(sim);
  out.particles.collected = out.records.size();
  out.particles.escaped = out.escapes.size();
  out.particles.escaped_through_wall = 0;
  out.particles.escaped_over_rim = 0;
  out.particles.escaped_behind_upper_end = 0;
  for (const auto& e : out.escapes) {
    out.particles.escaped_through_wall += e.place == geometry::Place::kThroughWall;
    out.particles.escaped_over_rim += e.place == geometry::Place::kOverRim;
    out.particles.escaped_behind_upper_end += e.place == geometry::Place::kBehindUpperEnd;
  }
  out.emptied = stage_ == Stage::kFlow && empty(sim);

  // The mixture as put in, the fill and the feeds: the small beads' share of the volume.
  double all = out.fill.volume, small = out.fill.phi_bar * out.fill.volume;
  for (std::size_t f = 0; f < feeds_.size(); ++f) {
    const insert::InsertSpec& spec = feeds_[f]->spec();
    double fed = 0.0, fed_small = 0.0, mass = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < spec.species.size(); ++k) {
      const insert::Inserted& got = feeds_[f]->inserted()[k];
      fed += got.volume;
      fed_small += cc_.by_bead()                                  ? got.below_cut
                   : spec.species[k].species == cc_.small.species ? got.volume
                                                                  : 0.0;
      mass += got.mass;
      count += got.count;
    }
    all += fed;
    small += fed_small;
    // The inflow stands for the fill in the summary's "fill".
    if (f == 0 && cc_.inflow) {
      out.inflow_mass = mass;
      out.inflow_count = count;
      out.fill.phi_bar = fed > 0.0 ? fed_small / fed : 0.0;
    }
  }
  const double phi_bar = feeds_.empty() ? out.fill.phi_bar : all > 0.0 ? small / all : 0.0;
  out.phi_bar = phi_bar;
  out.layers = collect(out.records, chute_, cc_.collection, CollectionSpec::Method::kLayers,
                       n_species, cc_.small, phi_bar);
  out.ballistic = collect(out.records, chute_, cc_.collection, CollectionSpec::Method::kBallistic,
                          n_species, cc_.small, phi_bar);
  // A periodic bed's regime is that of its last fifth (it has had time to develop); a finite
  // chute's, that of the flow passing.
  const std::vector<std::string> places = regime_places();
  out.regimes.clear();
  for (std::size_t k = 0; k < regime_.size(); ++k)
    out.regimes.push_back(flow_regime(regime_[k], chute_, places[k],
                                      chute_.spec().periodic ? 0.8 * out.flow_time : 0.0));
  if (chute_.spec().periodic && !regime_.empty()) {
    out.layers_after_1m = layers_after(regime_[0], 1.0, phi_bar);
    out.layers_steady = layers_over(regime_[0], 0.8 * out.flow_time, phi_bar);
  }
  out.max_overlap_ratio = sim.max_overlap_ratio();
  out.contacts_at_end = sim.own_contact_count();
  out.phase_times = sim.phase_times();
  out.neighbor_builds = sim.neighbor_builds();
  if (sim.domain()) {
    // The ranks' work summed; the wall time and the deepest overlap, the largest.
    double sums[3] = {out.settle.particle_steps, out.flow.particle_steps,
                      static_cast<double>(out.contacts_at_end)};
    sim.sum_over_ranks(sums);
    double most[3] = {out.settle.wall_time, out.flow.wall_time, out.max_overlap_ratio};
    sim.max_over_ranks(most);
    out.settle.particle_steps = sums[0];
    out.flow.particle_steps = sums[1];
    out.contacts_at_end = static_cast<std::size_t>(sums[2]);
    out.settle.wall_time = most[0];
    out.flow.wall_time = most[1];
    out.max_overlap_ratio = most[2];
    out.ranks = sim.split_report();
  }
  return out;
}

std::uint64_t ChuteRun::save(core::ArchiveWriter& a, const engine::RunResult& so_far) const {
  a.section("chute-run");
  a.put(stage_);
  a.put(attempt_);
  a.put(volume_);
  a.put_vector(std::vector<std::uint64_t>(counts_.begin(), counts_.end()));
  a.put(next_check_);
  a.put(rng_.state());
  a.put(static_cast<std::uint64_t>(roughness_));
  a.put(out_.fill);
  a.put(out_.release_time);
  engine::RunResult settle = out_.settle, flow = out_.flow;
  (stage_ == Stage::kSettle ? settle : flow) += so_far;
  if (sim_->domain()) {
    // The whole run's work, summed over the ranks, and its longest wall time.
    double sums[2] = {settle.particle_steps, flow.particle_steps};
    sim_->sum_over_ranks(sums);
    double most[2] = {settle.wall_time, flow.wall_time};
    sim_->max_over_ranks(most);
    settle.particle_steps = sums[0];
    flow.particle_steps = sums[1];
    settle.wall_time = most[0];
    flow.wall_time = most[1];
  }
  a.put(settle);
  a.put(flow);
  sim_->save(a);
  if (sim_->domain())
    exit_->save_gathered(a, *sim_);
  else
    exit_->save(a);
  a.put<std::uint64_t>(feeds_.size());
  for (const auto& f : feeds_) f->save(a);
  for (engine::Observer* o : writers_) o->gather(*sim_);
  std::vector<const engine::Observer*> observers(writers_.begin(), writers_.end());
  for (const auto& m : out_.monitors) observers.push_back(&m);
  for (const auto& m : regime_) observers.push_back(&m);
  engine::save_observers(a, observers);
  return settle.steps + flow.steps;
}

void ChuteRun::restore(std::string_view state) {
  core::ArchiveReader a(state);
  a.expect_section("chute-run");
  a.get(stage_);
  if (stage_ != Stage::kSettle && stage_ != Stage::kFlow)
    throw core::ArchiveError("an unknown stage of the chute run");
  if (stage_ == Stage::kSettle && !cc_.fill)
    throw core::ArchiveError("saved while settling a fill this case does not have");
  a.get(attempt_);
  a.get(volume_);
  const auto counts = a.get_vector<std::uint64_t>();
  counts_.assign(counts.begin(), counts.end());
  if (cc_.fill && counts_.size() != cc_.fill->mix.size())
    throw core::ArchiveError("saved for a fill of a different mixture");
  a.get(next_check_);
  rng_ = core::Rng::from_state(a.get<std::uint64_t>());
  std::size_t roughness = 0;
  sim_.emplace(empty_chute(c_, chute_, roughness));
  roughness_ = a.get<std::uint64_t>();
  a.get(out_.fill);
  const double release_time = a.get<double>();
  a.get(out_.settle);
  a.get(out_.flow);
  sim_->restore(a);
  if (opt_.comm && opt_.comm->size() > 1) {
    sim_->split_over(*opt_.comm, 0);
    // The saved work is the whole run's: rank 0 carries it into the sum over the ranks.
    if (opt_.comm->rank() != 0) out_.settle.particle_steps = out_.flow.particle_steps = 0.0;
  }
  if (stage_ == Stage::kSettle && chute_.spec().periodic)
    sim_->set_gravity(chute_.normal_gravity());
  exit_ = std::make_unique<ExitRemoval>(chute_);
  if (stage_ == Stage::kFlow) {
    if (cc_.fill) finish_fill(false);
    start_flow(release_time);
  }
  exit_->restore(a);
  if (a.get<std::uint64_t>() != feeds_.size())
    throw core::ArchiveError("saved with a different inflow or [[insert]] entries");
  for (const auto& f : feeds_) f->restore(a);
  engine::restore_observers(a, checkpointed_observers());

  if (!a.at_end()) throw core::ArchiveError("trailing data after the chute run's state");
}

}  // namespace

engine::Simulation first_fill(const ChuteInput& c, std::vector<std::size_t>& counts) {
  const FillSpec& fill = *c.chute.fill;
  const geometry::Chute chute(c.chute.chute);
  counts = fill_counts(fill, first_fill_volume(c.chute, chute));
  std::size_t roughness = 0;
  engine::Simulation s = empty_chute(c, chute, roughness);
  core::Rng rng(fill.seed);
  place_or_refuse(s, c, chute, counts, rng);
  return s;
}

ChuteResult run_chute(const ChuteInput& c, const ChuteRunOptions& options) {
  return ChuteRun(c, options).run();
}

}  // namespace talus::chute
