#include "talus/output/wall_load_writer.hpp"

#include <fmt/format.h>

#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::output {

std::vector<WallLoad> wall_loads(const engine::Simulation& sim) {
  std::vector<WallLoad> loads(sim.walls().size());
  for (std::size_t w = 0; w < loads.size(); ++w) {
    const geometry::Motion& m = sim.walls()[w].motion;
    if (m.kind == geometry::Motion::Kind::kRotate) loads[w].about = m.axis_point;
  }
  const state::ParticleStore& p = sim.particles();
  sim.for_each_wall_contact([&](const engine::WallContact& c) {
    // The wall gets the reaction, at the contact point on its surface.
    WallLoad& load = loads[c.wall];
    const core::Vec3 at = p.x[c.i] + c.normal * (p.radius[c.i] - c.overlap);
    load.force -= c.force;
    load.torque -= core::cross(at - load.about, c.force);
  });
  if (sim.domain()) {
    // A split run's rank has its own beads' wall contacts: the loads are summed over the ranks.
    std::vector<double> sums;
    for (const WallLoad& l : loads) {
      for (int a = 0; a < 3; ++a) sums.push_back(l.force[a]);
      for (int a = 0; a < 3; ++a) sums.push_back(l.torque[a]);
    }
    sim.sum_over_ranks(sums);
    for (std::size_t w = 0; w < loads.size(); ++w) {
      for (int a = 0; a < 3; ++a) {
        loads[w].force[a] = sums[6 * w + static_cast<std::size_t>(a)];
        loads[w].torque[a] = sums[6 * w + 3 + static_cast<std::size_t>(a)];
      }
    }
  }
  return loads;
}

WallLoadWriter::WallLoadWriter(std::filesystem::path dir, double interval,
                               std::vector<std::string> names)
    : Observer(engine::Trigger::interval(interval)),
      dir_(std::move(dir)),
      names_(std::move(names)) {
  trigger().start(0.0);
}

void WallLoadWriter::restart_at(double time) {
  set_time_origin(time);
  rows_.clear();
  trigger().start(time);
}

void WallLoadWriter::observe(const engine::Simulation& sim) {
  rows_.push_back({time_of(sim.time()), wall_loads(sim)});
}

void WallLoadWriter::finish(const engine::Simulation& sim) {
  // The end is always a row, for the summary.
  if (rows_.empty() || rows_.back().time != time_of(sim.time())) observe(sim);
  if (sim.domain() && sim.domain()->rank() != 0) return;  // every rank has the rows; 0 writes
  std::string out = "time";
  for (const std::string& n : names_) {
    for (const char* q : {"fx", "fy", "fz", "tx", "ty", "tz"}) out += fmt::format(",{}_{}", n, q);
  }
  out += "\n";
  for (const WallLoadRow& r : rows_) {
    out += fmt::format("{:.9g}", r.time);
    for (const WallLoad& l : r.walls) {
      out += fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", l.force.x, l.force.y,
                         l.force.z, l.torque.x, l.torque.y, l.torque.z);
    }
    out += "\n";
  }
  io::write_file_atomically(dir_ / "walls.csv", out);
}

void WallLoadWriter::save(core::ArchiveWriter& out) const {
  out.section("walls");
  out.put<std::uint64_t>(rows_.size());
  for (const WallLoadRow& r : rows_) {
    out.put(r.time);
    out.put_vector(r.walls);
  }
}

void WallLoadWriter::restore(core::ArchiveReader& in) {
  in.expect_section("walls");
  const auto n = in.get<std::uint64_t>();
  rows_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    WallLoadRow r;
    in.get(r.time);
    in.get_vector(r.walls);
    if (r.walls.size() != names_.size())
      throw core::ArchiveError("wall loads saved for a different number of walls");
    rows_.push_back(std::move(r));
  }
}

}  // namespace talus::output
