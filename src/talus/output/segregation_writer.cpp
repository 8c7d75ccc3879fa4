#include "talus/output/segregation_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "talus/core/constants.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/measure/segregation.hpp"

namespace talus::output {

SegregationWriter::SegregationWriter(std::filesystem::path dir, SegregationSpec spec)
    : Observer(engine::Trigger::interval(spec.interval)),
      dir_(std::move(dir)),
      spec_(std::move(spec)) {
  trigger().start(0.0);
}

void SegregationWriter::restart_at(double time) {
  set_time_origin(time);
  rows_.clear();
  trigger().start(time);
}

namespace {

// Lacey's index of species `focus` over cubic cells of edge `cell` holding the moving beads.
double lacey_of(const state::ParticleStore& p, std::uint16_t focus, double cell) {
  std::unordered_map<std::uint64_t, measure::MixCell> cells;
  auto index = [cell](double x) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / cell)) + (1 << 20)) &
           0x1fffffu;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    const std::uint64_t key = (index(p.x[i].x) << 42) | (index(p.x[i].y) << 21) | index(p.x[i].z);
    measure::MixCell& c = cells[key];
    const double v = core::sphere_volume(p.radius[i]);
    c.volume += v;
    if (p.species[i] == focus) c.species_volume += v;
    ++c.count;
  }
  std::vector<measure::MixCell> list;
  list.reserve(cells.size());
  for (const auto& [key, c] : cells) list.push_back(c);
  return measure::lacey_index(list);
}

}  // namespace

SegregationRow SegregationWriter::sample(const engine::Simulation& sim) const {
  if (!sim.domain())
    return row_of(
        sim.particles(), sim.time(), [&](std::size_t i) { return sim.velocity(i); },
        [&](std::size_t i) { return sim.angular_velocity(i); });
  // A split run's moving beads, every rank's, on every rank.
  const state::ParticleStore all = sim.gather_particles(
      [](const state::ParticleStore& p, std::size_t i) { return !p.is_fixed(i); });
  return row_of(
      all, sim.time(), [&](std::size_t i) { return all.v[i]; },
      [&](std::size_t i) { return all.w[i]; });
}

template <class Velocity, class Spin>
SegregationRow SegregationWriter::row_of(const state::ParticleStore& p, double time,
                                         Velocity&& velocity, Spin&& spin) const {
  const std::size_t k = spec_.labels.size();
  SegregationRow row;
  row.time = time_of(time);
  std::vector<double> sum(k, 0.0);
  std::vector<std::size_t> count(k, 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fixed(i)) continue;
    const double h = spec_.height ? spec_.height(p.x[i]) : p.x[i].z;
    if (p.species[i] < k) {
      sum[p.species[i]] += h;
      ++count[p.species[i]];
    }
    const core::Vec3 v = velocity(i), w = spin(i);
    row.translational += 0.5 * p.mass[i] * core::norm2(v);
    row.rotational += 0.5 * 0.4 * p.mass[i] * p.radius[i] * p.radius[i] * core::norm2(w);
  }
  row.mean_height.assign(k, measure::kNoData);
  double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
  for (std::size_t s = 0; s < k; ++s) {
    if (count[s] == 0) continue;
    row.mean_height[s] = sum[s] / static_cast<double>(count[s]);
    hi = std::max(hi, row.mean_height[s]);
    lo = std::min(lo, row.mean_height[s]);
  }
  row.separation = hi >= lo ? hi - lo : measure::kNoData;
  row.lacey = lacey_of(p, spec_.focus, spec_.cell);
  return row;
}

void SegregationWriter::observe(const engine::Simulation& sim) { rows_.push_back(sample(sim)); }

void SegregationWriter::finish(const engine::Simulation& sim) {
  if (sim.domain() && sim.domain()->rank() != 0) return;  // every rank has the rows; 0 writes
  std::string seg = "time";
  for (std::size_t k = 0; k < spec_.labels.size(); ++k)
    if (spec_.moving[k]) seg += ",com_" + spec_.labels[k];
  seg += ",separation,lacey\n";
  std::string energy = "time,translational,rotational\n";
  for (const SegregationRow& r : rows_) {
    seg += fmt::format("{:.9g}", r.time);
    for (std::size_t k = 0; k < r.mean_height.size(); ++k)
      if (spec_.moving[k]) seg += fmt::format(",{:.9g}", r.mean_height[k]);
    seg += fmt::format(",{:.9g},{:.6g}\n", r.separation, r.lacey);
    energy += fmt::format("{:.9g},{:.9g},{:.9g}\n", r.time, r.translational, r.rotational);
  }
  io::write_file_atomically(dir_ / "segregation.csv", seg);
  io::write_file_atomically(dir_ / "energy.csv", energy);
}

void SegregationWriter::save(core::ArchiveWriter& out) const {
  out.section("segregation");
  out.put<std::uint64_t>(rows_.size());
  for (const SegregationRow& r : rows_) {
    out.put(r.time);
    out.put_vector(r.mean_height);
    out.put(r.separation);
    out.put(r.lacey);
    out.put(r.translational);
    out.put(r.rotational);
  }
}

void SegregationWriter::restore(core::ArchiveReader& in) {
  in.expect_section("segregation");
  const auto n = in.get<std::uint64_t>();
  rows_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    SegregationRow r;
    in.get(r.time);
    in.get_vector(r.mean_height);
    if (r.mean_height.size() != spec_.labels.size())
      throw core::ArchiveError("segregation rows saved for a different number of species");
    in.get(r.separation);
    in.get(r.lacey);
    in.get(r.translational);
    in.get(r.rotational);
    rows_.push_back(std::move(r));
  }
}

}  // namespace talus::output
