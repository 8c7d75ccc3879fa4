#include "talus/chute/inflow.hpp"

#include <algorithm>
#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/insert/random_fill.hpp"

namespace talus::chute {

Inflow::Inflow(const geometry::Chute& chute, chute::InflowSpec spec, measure::SmallRule small,
               double batch_interval)
    : chute_(chute),
      spec_(std::move(spec)),
      interval_(batch_interval),
      owed_(spec_.mix.size(), 0.0),
      rng_(spec_.seed),
      inserted_counts_(spec_.mix.size(), 0),
      small_(small),
      sizes_(spec_.mix.size()) {
  for (std::size_t k = 0; k < spec_.mix.size(); ++k) {
    if (spec_.mix[k].sizes)
      sizes_[k] = insert::SizeSampler(*spec_.mix[k].sizes, spec_.seed * 0x9e3779b97f4a7c15ULL + k);
  }
}

bool Inflow::backlog_empty() const {
  for (std::size_t k = 0; k < owed_.size(); ++k) {
    const insert::MixSpecies& s = spec_.mix[k];
    // A distribution's next bead is owed from half its mass on (see update).
    const double m = s.sizes ? 0.5 * core::sphere_mass(0.5 * sizes_[k].peek(), s.density)
                             : core::sphere_mass(0.5 * s.diameter, s.density);
    if (owed_[k] >= m) return false;
  }
  return true;
}

bool Inflow::place_one(engine::Simulation& sim, const insert::Region& region, std::size_t k,
                       double d) {
  std::vector<std::size_t> one(spec_.mix.size(), 0);
  one[k] = 1;
  // A distribution's bead as a species of its one size.
  std::vector<insert::MixSpecies> sized;
  if (spec_.mix[k].sizes) {
    sized = spec_.mix;
    sized[k].diameter = d;
    sized[k].sizes = nullptr;
  }
  try {
    const auto placed = insert::random_fill(sized.empty() ? spec_.mix : sized, one, region,
                                            sim.particles(), rng_, 200);
    sim.add_particle(placed.front());
  } catch (const insert::FillError&) {
    return false;
  }
  const double m = core::sphere_mass(0.5 * d, spec_.mix[k].density);
  const double v = core::sphere_volume(0.5 * d);
  owed_[k] -= m;
  inserted_mass_ += m;
  ++inserted_;
  ++inserted_counts_[k];
  inserted_volume_ += v;
  if (small_(spec_.mix[k].species, d)) small_volume_ += v;
  return true;
}

void Inflow::update(engine::Simulation& sim) {
  const double t = sim.time();
  if (t < next_batch_) return;
  // Mass due since the last batch; the windows add up exactly to the inflow's duration.
  const double window = std::min(t, spec_.duration) - std::min(last_batch_, spec_.duration);
  last_batch_ = t;
  next_batch_ = t + interval_;
  std::vector<std::size_t> counts(spec_.mix.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < spec_.mix.size(); ++k) {
    const insert::MixSpecies& s = spec_.mix[k];
    owed_[k] += window * spec_.rate * s.fraction;
    if (s.sizes) {
      any = any || owed_[k] >= 0.5 * core::sphere_mass(0.5 * sizes_[k].peek(), s.density);
    } else {
      counts[k] = static_cast<std::size_t>(
          std::floor(owed_[k] / core::sphere_mass(0.5 * s.diameter, s.density)));
      any = any || counts[k] > 0;
    }
  }
  if (!any) return;

  // The inlet: a slab 4 large diameters long around s, the upper two thirds of the section.
  const auto& c = *chute_.spec().section;
  double d_max = 0.0;
  for (const auto& s : spec_.mix) d_max = std::max(d_max, s.diameter);
  const double s0 = spec_.position, half = 2.0 * d_max, b = chute_.spec().base->elevation(s0);
  insert::Region region;
  region.lo = {s0 - half, -c.half_width(c.depth()), b + c.depth() / 3.0};
  region.hi = {s0 + half, c.half_width(c.depth()), b + c.depth()};
  region.contains = [&](const core::Vec3& x, double r) {
    return c.contains(x.y, x.z - chute_.spec().base->elevation(x.x), r);
  };
  // Place what fits now; what does not stays owed for the next batch. A distribution's beads
  // go in while half a bead or more is owed, so that its mass ends within half a bead.
  for (std::size_t k = 0; k < spec_.mix.size(); ++k) {
    const insert::MixSpecies& s = spec_.mix[k];
    if (!s.sizes) {
      for (std::size_t n = 0; n < counts[k]; ++n) {
        if (!place_one(sim, region, k, s.diameter)) break;
      }
      continue;
    }
    for (;;) {
      const double d = sizes_[k].peek();
      const double m = core::sphere_mass(0.5 * d, s.density);
      if (owed_[k] < 0.5 * m || !place_one(sim, region, k, d)) break;
      sizes_[k].commit(m);
    }
  }
}

void Inflow::save(core::ArchiveWriter& out) const {
  out.section("inflow");
  out.put(next_batch_);
  out.put(last_batch_);
  out.put_vector(owed_);
  out.put(rng_.state());
  out.put(inserted_mass_);
  out.put(static_cast<std::uint64_t>(inserted_));
  std::vector<std::uint64_t> counts(inserted_counts_.begin(), inserted_counts_.end());
  out.put_vector(counts);
  out.put(inserted_volume_);
  out.put(small_volume_);
  for (const insert::SizeSampler& s : sizes_) s.save(out);
}

void Inflow::restore(core::ArchiveReader& in) {
  in.expect_section("inflow");
  in.get(next_batch_);
  in.get(last_batch_);
  const std::size_t species = owed_.size();
  in.get_vector(owed_);
  rng_ = core::Rng::from_state(in.get<std::uint64_t>());
  in.get(inserted_mass_);
  inserted_ = in.get<std::uint64_t>();
  const auto counts = in.get_vector<std::uint64_t>();
  if (owed_.size() != species || counts.size() != species)
    throw core::ArchiveError("inflow saved for a different mixture");
  inserted_counts_.assign(counts.begin(), counts.end());
  in.get(inserted_volume_);
  in.get(small_volume_);
  for (insert::SizeSampler& s : sizes_) s.restore(in);
}

}  // namespace talus::chute
