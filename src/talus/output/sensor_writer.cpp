#include "talus/output/sensor_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::output {

namespace {
constexpr double kUnseen = std::numeric_limits<double>::quiet_NaN();
constexpr double kNone = -std::numeric_limits<double>::infinity();

void append_look(core::Bytes& out, std::uint32_t id, const core::Vec3& x) {
  core::append_bytes(out, id);
  core::append_bytes(out, x);
}

// Every rank's looks (append_look), on every rank: f(id, x) for each.
template <class F>
void for_each_look_sent(const engine::Simulation& sim, const core::Bytes& mine, F&& f) {
  for (const core::Bytes& b : sim.domain()->comm().all_gather(mine)) {
    core::ByteReader in(b);
    while (!in.at_end()) {
      const auto id = in.get<std::uint32_t>();
      f(id, in.get<core::Vec3>());
    }
  }
}
}  // namespace

SensorWriter::SensorWriter(std::filesystem::path dir, double interval,
                           std::vector<SensorSpec> sensors, std::vector<std::string> species_labels)
    : Observer(engine::Trigger::every_step()),
      dir_(std::move(dir)),
      interval_(interval),
      sensors_(std::move(sensors)),
      labels_(std::move(species_labels)),
      mine_(none()),
      total_(none()) {}

SensorWriter::Tally SensorWriter::none() const {
  const std::size_t n = sensors_.size() * labels_.size();
  return {std::vector<double>(n, 0.0), std::vector<std::int64_t>(n, 0),
          std::vector<double>(sensors_.size(), kUnseen),
          std::vector<double>(sensors_.size(), kUnseen)};
}

void SensorWriter::observe(const engine::Simulation& sim) {
  const state::ParticleStore& p = sim.particles();
  // Step 0 again: a new simulation (a chute refilled), whose ids are not the last one's.
  if (sim.step_count() == 0) ++looks_;
  const std::uint64_t look = ++looks_;
  if (seen_.size() < p.next_id()) {
    seen_.resize(p.next_id(), {kUnseen, kUnseen, kUnseen});
    seen_at_.resize(p.next_id(), 0);
  }
  split_ = sim.domain() != nullptr;
  take_share(sim);
  if (split_) {
    // Ownership changes at the rebuilds only; every rank asks at the same step.
    if (sim.any_rank(sim.neighbor_builds() != builds_before_)) hand_over(sim, look - 1);
    builds_before_ = sim.neighbor_builds();
  }
  const neighbor::PeriodicBox& box = sim.settings().box;
  double jump = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) jump = std::min(jump, 0.5 * box.length(a));
  const std::size_t own = sim.owned_count();
  for (std::size_t i = 0; i < own; ++i) {
    core::Vec3& before = seen_[p.id[i]];
    const core::Vec3 now = p.x[i];
    const bool looked = seen_at_[p.id[i]] == look - 1 && !std::isnan(before.x);
    if (looked && core::norm2(now - before) < jump * jump) {
      for (std::size_t s = 0; s < sensors_.size(); ++s) {
        const SensorSpec& sn = sensors_[s];
        const double a = core::dot(before - sn.point, sn.normal);
        const double b = core::dot(now - sn.point, sn.normal);
        if ((a > 0.0) == (b > 0.0)) continue;
        // Where the centre's path met the plane, for the disc.
        const core::Vec3 at = before + (now - before) * (a / (a - b));
        const core::Vec3 off = at - sn.point - sn.normal * core::dot(at - sn.point, sn.normal);
        if (sn.radius > 0.0 && core::norm2(off) > sn.radius * sn.radius) continue;
        const double sign = b > 0.0 ? 1.0 : -1.0;
        const std::size_t k = s * labels_.size() + p.species[i];
        mine_.mass[k] += sign * p.mass[i];
        mine_.count[k] += b > 0.0 ? 1 : -1;
        if (std::isnan(mine_.first[s])) mine_.first[s] = sim.time();
        mine_.last[s] = sim.time();
      }
    }
    before = now;
    seen_at_[p.id[i]] = look;
  }
  if (split_) mine_before_.assign(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(own));
  if (sim.time() >= next_row_ - 0.5 * sim.settings().time_step) {
    rows_.push_back({time_of(sim.time()), summed(sim).mass});
    next_row_ += interval_;
  }
}

void SensorWriter::hand_over(const engine::Simulation& sim, std::uint64_t look_before) {
  const state::ParticleStore& p = sim.particles();
  std::vector<char> own(p.next_id(), 0);
  for (std::size_t i = 0; i < sim.owned_count(); ++i) own[p.id[i]] = 1;
  // The beads this rank had at the last look and has no longer (moved on, or removed).
  core::Bytes out;
  for (const std::uint32_t id : mine_before_) {
    if (!own[id] && seen_at_[id] == look_before) append_look(out, id, seen_[id]);
  }
  for_each_look_sent(sim, out, [&](std::uint32_t id, const core::Vec3& x) {
    if (own[id] && seen_at_[id] != look_before) {
      seen_[id] = x;
      seen_at_[id] = look_before;
    }
  });
}

void SensorWriter::take_share(const engine::Simulation& sim) {
  // A restored run's tallies are the whole run's, on every rank: rank 0 carries them on.
  if (whole_run_ && sim.domain() && sim.domain()->rank() != 0) mine_ = none();
  whole_run_ = false;
}

SensorWriter::Tally SensorWriter::summed(const engine::Simulation& sim) {
  if (!sim.domain()) return mine_;
  take_share(sim);
  // One sum (masses, then counts) and one maximum (the first crossings negated, then the last).
  const std::size_t n = mine_.mass.size(), m = sensors_.size();
  std::vector<double> sums = mine_.mass, most(2 * m);
  sums.insert(sums.end(), mine_.count.begin(), mine_.count.end());
  for (std::size_t s = 0; s < m; ++s) {
    most[s] = std::isnan(mine_.first[s]) ? kNone : -mine_.first[s];
    most[m + s] = std::isnan(mine_.last[s]) ? kNone : mine_.last[s];
  }
  sim.sum_over_ranks(sums);
  sim.max_over_ranks(most);
  Tally t = none();
  for (std::size_t k = 0; k < n; ++k) {
    t.mass[k] = sums[k];
    t.count[k] = static_cast<std::int64_t>(sums[n + k]);
  }
  for (std::size_t s = 0; s < m; ++s) {
    if (most[s] != kNone) t.first[s] = -most[s];
    if (most[m + s] != kNone) t.last[s] = most[m + s];
  }
  return t;
}

const SensorWriter::Tally& SensorWriter::totals() const { return split_ ? total_ : mine_; }

void SensorWriter::gather(const engine::Simulation& sim) {
  if (!sim.domain()) return;  // one process saves its own tallies and looks
  total_ = summed(sim);
  // Every bead's look from the rank that owns it.
  const state::ParticleStore& p = sim.particles();
  core::Bytes mine;
  for (std::size_t i = 0; i < sim.owned_count(); ++i) append_look(mine, p.id[i], seen_[p.id[i]]);
  seen_all_.assign(seen_.size(), {kUnseen, kUnseen, kUnseen});
  for_each_look_sent(sim, mine, [&](std::uint32_t id, const core::Vec3& x) { seen_all_[id] = x; });
}

void SensorWriter::finish(const engine::Simulation& sim) {
  total_ = summed(sim);
  if (rows_.empty() || rows_.back().time != time_of(sim.time()))
    rows_.push_back({time_of(sim.time()), total_.mass});
  if (sim.domain() && sim.domain()->rank() != 0) return;  // every rank has the rows; 0 writes
  std::string out = "time";
  for (const SensorSpec& s : sensors_) {
    for (const std::string& l : labels_) out += fmt::format(",{}_{}_kg", s.name, l);
  }
  out += "\n";
  for (const SensorRow& r : rows_) {
    out += fmt::format("{:.9g}", r.time);
    for (double m : r.mass) out += fmt::format(",{:.9g}", m);
    out += "\n";
  }
  io::write_file_atomically(dir_ / "sensors.csv", out);
}

void SensorWriter::save(core::ArchiveWriter& out) const {
  // A split run's tallies and looks over every rank (gather); one process's are its own.
  out.section("sensors");
  out.put(next_row_);
  const Tally& t = totals();
  out.put_vector(t.mass);
  out.put_vector(t.count);
  out.put_vector(t.first);
  out.put_vector(t.last);
  out.put_vector(split_ ? seen_all_ : seen_);
  out.put<std::uint64_t>(rows_.size());
  for (const SensorRow& r : rows_) {
    out.put(r.time);
    out.put_vector(r.mass);
  }
}

void SensorWriter::restore(core::ArchiveReader& in) {
  in.expect_section("sensors");
  const std::size_t n = mine_.mass.size();
  Tally t;
  in.get(next_row_);
  in.get_vector(t.mass);
  in.get_vector(t.count);
  in.get_vector(t.first);
  in.get_vector(t.last);
  in.get_vector(seen_);
  if (t.mass.size() != n || t.count.size() != n || t.first.size() != sensors_.size() ||
      t.last.size() != sensors_.size())
    throw core::ArchiveError("sensors saved for other sensors or species");
  // The saved tallies are the whole run's (a split run's rank 0 carries them on: summed), and
  // every look saved is taken as the last (each rank then has every bead's).
  mine_ = total_ = std::move(t);
  whole_run_ = true;
  looks_ = 1;
  seen_at_.assign(seen_.size(), looks_);
  mine_before_.clear();
  builds_before_ = static_cast<std::size_t>(-1);
  const auto rows = in.get<std::uint64_t>();
  rows_.clear();
  for (std::uint64_t k = 0; k < rows; ++k) {
    SensorRow r;
    in.get(r.time);
    in.get_vector(r.mass);
    if (r.mass.size() != n) throw core::ArchiveError("a sensor row of another size");
    rows_.push_back(std::move(r));
  }
}

}  // namespace talus::output
