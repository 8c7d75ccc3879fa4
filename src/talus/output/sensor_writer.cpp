#include "talus/output/sensor_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::output {

namespace {
constexpr double kUnseen = std::numeric_limits<double>::quiet_NaN();
}

SensorWriter::SensorWriter(std::filesystem::path dir, double interval,
                           std::vector<SensorSpec> sensors, std::vector<std::string> species_labels)
    : Observer(engine::Trigger::every_step()),
      dir_(std::move(dir)),
      interval_(interval),
      sensors_(std::move(sensors)),
      labels_(std::move(species_labels)),
      mass_(sensors_.size() * labels_.size(), 0.0),
      count_(sensors_.size() * labels_.size(), 0),
      first_(sensors_.size(), kUnseen),
      last_(sensors_.size(), kUnseen) {}

void SensorWriter::observe(const engine::Simulation& sim) {
  const state::ParticleStore& p = sim.particles();
  if (seen_.size() < p.next_id()) seen_.resize(p.next_id(), {kUnseen, kUnseen, kUnseen});
  const neighbor::PeriodicBox& box = sim.settings().box;
  double jump = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) jump = std::min(jump, 0.5 * box.length(a));
  for (std::size_t i = 0; i < p.size(); ++i) {
    core::Vec3& before = seen_[p.id[i]];
    const core::Vec3 now = p.x[i];
    if (!std::isnan(before.x) && core::norm2(now - before) < jump * jump) {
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
        mass_[k] += sign * p.mass[i];
        count_[k] += b > 0.0 ? 1 : -1;
        if (std::isnan(first_[s])) first_[s] = sim.time();
        last_[s] = sim.time();
      }
    }
    before = now;
  }
  if (sim.time() >= next_row_ - 0.5 * sim.settings().time_step) {
    add_row(time_of(sim.time()));
    next_row_ += interval_;
  }
}

void SensorWriter::add_row(double time) { rows_.push_back({time, mass_}); }

void SensorWriter::finish(const engine::Simulation& sim) {
  if (rows_.empty() || rows_.back().time != time_of(sim.time())) add_row(time_of(sim.time()));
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
  out.section("sensors");
  out.put(next_row_);
  out.put_vector(mass_);
  out.put_vector(count_);
  out.put_vector(first_);
  out.put_vector(last_);
  out.put_vector(seen_);
  out.put<std::uint64_t>(rows_.size());
  for (const SensorRow& r : rows_) {
    out.put(r.time);
    out.put_vector(r.mass);
  }
}

void SensorWriter::restore(core::ArchiveReader& in) {
  in.expect_section("sensors");
  const std::size_t n = mass_.size();
  in.get(next_row_);
  in.get_vector(mass_);
  in.get_vector(count_);
  in.get_vector(first_);
  in.get_vector(last_);
  in.get_vector(seen_);
  if (mass_.size() != n || count_.size() != n || first_.size() != sensors_.size() ||
      last_.size() != sensors_.size())
    throw core::ArchiveError("sensors saved for other sensors or species");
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
