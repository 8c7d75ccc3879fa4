#include "talus/insert/insertion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/core/stop_signal.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/insert/random_fill.hpp"

namespace talus::insert {

double InsertSpec::largest_diameter() const {
  double d = 0.0;
  for (const InsertSpecies& s : species) d = std::max(d, s.sizes.max());
  return d;
}

double InsertSpec::fraction_mass() const {
  double volume_per_kg = 0.0;
  for (const InsertSpecies& s : species) volume_per_kg += s.fraction / s.density;
  return target * region.volume() / volume_per_kg;
}

double InsertSpec::planned_mass() const {
  switch (amount) {
    case Amount::kRate:
      return target * (stop - start);
    case Amount::kMass:
      return target;
    case Amount::kVolumeFraction:
      return fraction_mass();
    case Amount::kCount:
      break;
  }
  return 0.0;
}

double InsertSpec::planned_beads() const {
  return amount == Amount::kCount ? target : expected_beads(planned_mass());
}

double InsertSpec::expected_beads(double mass) const {
  double n = 0.0;
  for (const InsertSpecies& s : species)
    n += s.fraction * mass / (s.density * s.sizes.mean_volume());
  return n;
}

Insertion::Insertion(InsertSpec spec)
    : spec_(std::move(spec)), inserted_(spec_.species.size()), rng_(spec_.seed) {
  // The sizes from a stream of their own, so that they do not depend on how many draws the
  // placement took.
  for (std::size_t k = 0; k < spec_.species.size(); ++k)
    samplers_.emplace_back(spec_.species[k].sizes, spec_.seed * 0x9e3779b97f4a7c15ULL + k + 1);
  next_batch_ = spec_.start;
}

namespace {
// Whether `time` has reached `t`, to half a step (the step's times are rounded sums).
bool reached(double time, double t, double dt) { return time >= t - 0.5 * dt; }
}  // namespace

void Insertion::update(engine::Simulation& sim) {
  if (finished_ || !reached(sim.time(), next_batch_, sim.settings().time_step)) return;
  if (spec_.amount == InsertSpec::Amount::kRate)
    insert_rate(sim);
  else
    insert_once(sim);
}

Region Insertion::region(const engine::Simulation& sim) const {
  Region region;
  region.lo = spec_.region.lo;
  region.hi = spec_.region.hi;
  region.contains = [this, &sim](const core::Vec3& x, double r) {
    if (!spec_.region.holds(x, r)) return false;
    for (std::size_t w = 0; w < sim.walls().size(); ++w) {
      if (sim.wall_active(w) && geometry::nearest_at(sim.walls()[w], x, sim.time()).distance < r)
        return false;
    }
    return true;
  };
  return region;
}

state::ParticleStore Insertion::nearby(const engine::Simulation& sim) const {
  if (!sim.domain()) return {};
  // Every rank's beads that a new one in the region could touch: within the largest new
  // diameter and a pair cut-off (twice the largest radius there) of the region's box. Every
  // rank then places the same beads, from the same random stream.
  const double reach = spec_.largest_diameter() + sim.domain()->ghost_width();
  const core::Vec3 lo = spec_.region.lo, hi = spec_.region.hi;
  return sim.gather_particles([&](const state::ParticleStore& p, std::size_t i) {
    for (int a = 0; a < 3; ++a) {
      if (p.x[i][a] < lo[a] - reach || p.x[i][a] > hi[a] + reach) return false;
    }
    return true;
  });
}

std::size_t Insertion::next_species(double due, const std::vector<char>& blocked) {
  double total = 0.0;
  for (const Inserted& i : inserted_) total += i.mass;
  // The species furthest behind its share of the mass, of those still owed a bead (at least
  // half of its next one, so that the mass ends within half a bead of what is due).
  std::size_t best = spec_.species.size();
  double best_score = 0.0;
  for (std::size_t k = 0; k < spec_.species.size(); ++k) {
    if (blocked[k]) continue;
    const InsertSpecies& s = spec_.species[k];
    const double m = core::sphere_mass(0.5 * samplers_[k].peek(), s.density);
    if (s.fraction * due - inserted_[k].mass < 0.5 * m) continue;
    const double score = s.fraction * (total + m) - inserted_[k].mass;
    if (best == spec_.species.size() || score > best_score) {
      best = k;
      best_score = score;
    }
  }
  return best;
}

void Insertion::take(std::size_t k) {
  const double d = samplers_[k].peek();
  const double m = core::sphere_mass(0.5 * d, spec_.species[k].density);
  const double v = core::sphere_volume(0.5 * d);
  samplers_[k].commit(m);
  inserted_[k].mass += m;
  inserted_[k].volume += v;
  if (d < spec_.cut_size) inserted_[k].below_cut += v;
  ++inserted_[k].count;
}

state::ParticleInit Insertion::bead(std::size_t k, double diameter) const {
  state::ParticleInit p;
  p.species = spec_.species[k].species;
  p.material = spec_.species[k].material;
  p.radius = 0.5 * diameter;
  p.velocity = spec_.velocity;
  return p;
}

void Insertion::insert_once(engine::Simulation& sim) {
  const bool count = spec_.amount == InsertSpec::Amount::kCount;
  const double due = count ? HUGE_VAL : spec_.planned_mass();
  const auto limit = count ? static_cast<std::size_t>(spec_.target) : ~std::size_t{0};
  // All the beads drawn first, then placed largest first: a random fill of mixed sizes packs
  // far denser so, the small beads finding room between the large ones.
  std::vector<std::pair<double, std::size_t>> beads;  // diameter, species
  const std::vector<char> none(spec_.species.size(), 0);
  while (beads.size() < limit) {
    const std::size_t k = next_species(due, none);
    if (k == spec_.species.size()) break;
    beads.emplace_back(samplers_[k].peek(), k);
    take(k);
  }
  std::stable_sort(beads.begin(), beads.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  const Region where = region(sim);
  const state::ParticleStore near = nearby(sim);
  Placer placer(where, sim.domain() ? near : sim.particles(), 0.5 * spec_.largest_diameter());
  double solid = 0.0;
  std::vector<state::ParticleInit> placed;
  for (std::size_t n = 0; n < beads.size(); ++n) {
    // (A split run's ranks place together: a signal is taken between steps.)
    if ((n & 0xfff) == 0xfff && !sim.domain()) core::stop_if_requested("inserting beads");
    state::ParticleInit p = bead(beads[n].second, beads[n].first);
    if (!placer.place(p.radius, rng_, spec_.max_tries, p.position))
      throw core::InputError(
          spec_.key, spec_.line,
          fmt::format("{}: no free place for bead {} of {} (of {:.4g} m) after {} random tries: "
                      "the region is too full for a random fill, at a solid volume fraction of "
                      "{:.3g} so far (one jams near 0.3, a mixture of sizes a little above): "
                      "enlarge the region, insert fewer beads, or insert at a rate and let "
                      "them settle",
                      spec_.key, n + 1, beads.size(), 2.0 * p.radius, spec_.max_tries,
                      solid / spec_.region.volume()));
    solid += core::sphere_volume(p.radius);
    placed.push_back(p);
  }
  sim.add_particles(placed);
  due_ = due;
  if (count) {
    due_ = 0.0;
    for (const Inserted& i : inserted_) due_ += i.mass;
  }
  finished_ = true;
}

void Insertion::insert_rate(engine::Simulation& sim) {
  // Each batch puts in the mass due by the next one (the first, at the start, that of the
  // first interval), so the stream begins at once and its last batch ends it at the stop.
  const double t = std::min(sim.time() + spec_.interval, spec_.stop);
  due_ = spec_.target * std::max(0.0, t - spec_.start);
  // What is due now, one bead at a time; a species whose bead finds no place waits for the
  // next batch with that same bead.
  const Region where = region(sim);
  const state::ParticleStore near = nearby(sim);
  Placer placer(where, sim.domain() ? near : sim.particles(), 0.5 * spec_.largest_diameter());
  std::vector<char> blocked(spec_.species.size(), 0);
  std::vector<state::ParticleInit> placed;
  for (std::size_t k; (k = next_species(due_, blocked)) != spec_.species.size();) {
    state::ParticleInit p = bead(k, samplers_[k].peek());
    if (!placer.place(p.radius, rng_, spec_.max_tries, p.position)) {
      blocked[k] = 1;
      continue;
    }
    placed.push_back(p);
    take(k);
  }
  sim.add_particles(placed);
  next_batch_ = sim.time() + spec_.interval;
  if (!reached(sim.time(), spec_.stop, sim.settings().time_step)) return;
  // After the stop, until the last beads due have found a place.
  finished_ =
      next_species(due_, std::vector<char>(spec_.species.size(), 0)) == spec_.species.size();
}

void Insertion::save(core::ArchiveWriter& out) const {
  out.section("insert");
  out.put(next_batch_);
  out.put(due_);
  out.put(static_cast<std::uint8_t>(finished_));
  out.put(rng_.state());
  out.put_vector(inserted_);
  for (const SizeSampler& s : samplers_) s.save(out);
}

void Insertion::restore(core::ArchiveReader& in) {
  in.expect_section("insert");
  in.get(next_batch_);
  in.get(due_);
  finished_ = in.get<std::uint8_t>() != 0;
  rng_ = core::Rng::from_state(in.get<std::uint64_t>());
  const std::size_t species = inserted_.size();
  in.get_vector(inserted_);
  if (inserted_.size() != species)
    throw core::ArchiveError("an insertion saved for a different list of species");
  for (SizeSampler& s : samplers_) s.restore(in);
}

}  // namespace talus::insert
