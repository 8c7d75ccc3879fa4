#include "talus/insert/outlet.hpp"

#include <algorithm>

#include "talus/core/records.hpp"
#include "talus/engine/simulation.hpp"

namespace talus::insert {

void Outlet::update(engine::Simulation& sim) {
  const state::ParticleStore& p = sim.particles();
  bool any = false;
  // A split run's rank takes out its own beads (gather() collects the records).
  for (std::size_t i = 0; i < sim.owned_count(); ++i) {
    if (p.is_fixed(i) || !spec_.takes(p.x[i])) continue;
    if (!any) flag_.assign(p.size(), 0);
    any = true;
    flag_[i] = 1;
    OutletRecord r;
    r.time = sim.time();
    r.id = p.id[i];
    r.species = p.species[i];
    r.mass = p.mass[i];
    r.diameter = 2.0 * p.radius[i];
    r.position = p.x[i];
    r.velocity = sim.velocity(i);
    records_.push_back(r);
  }
  if (any) sim.remove_particles(flag_);
}

void Outlet::gather(const engine::Simulation& sim) {
  if (!sim.domain()) return;
  core::Bytes mine;
  core::append_bytes(mine, records_.data(), records_.size());
  records_.clear();
  for (const core::Bytes& b : sim.domain()->comm().all_gather(mine)) {
    core::ByteReader in(b);
    while (!in.at_end()) records_.push_back(in.get<OutletRecord>());
  }
  // A bead is taken out once: the records every rank holds from an earlier gather are kept
  // once.
  core::first_of_each_bead(records_);
}

void Outlet::save(core::ArchiveWriter& out) const {
  out.section("outlet");
  out.put_vector(records_);
}

void Outlet::restore(core::ArchiveReader& in) {
  in.expect_section("outlet");
  in.get_vector(records_);
}

double steady_rate(const std::vector<double>& time, const std::vector<double>& mass) {
  if (time.size() < 10) return 0.0;
  double total = 0.0;
  for (double m : mass) total += m;
  // Sums for the slope of the cumulative mass against time over the middle of the discharge.
  double n = 0.0, st = 0.0, sm = 0.0, stt = 0.0, stm = 0.0, cum = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    cum += mass[k];
    if (cum < 0.2 * total || cum > 0.8 * total) continue;
    n += 1.0;
    st += time[k];
    sm += cum;
    stt += time[k] * time[k];
    stm += time[k] * cum;
  }
  const double var = n * stt - st * st;
  return n >= 3.0 && var > 0.0 ? (n * stm - st * sm) / var : 0.0;
}

}  // namespace talus::insert
