#include "talus/output/trajectory_writer.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

#include "talus/engine/simulation.hpp"

namespace talus::output {

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& file,
                                   std::optional<std::vector<std::uint32_t>> ids,
                                   std::int64_t every, bool resuming)
    : Observer(engine::Trigger::every_steps(static_cast<std::uint64_t>(every))),
      file_(file, !resuming),
      ids_(std::move(ids)) {
  if (!resuming) file_.stream() << "time,id,x,y,z,vx,vy,vz,wx,wy,wz\n";
}

void TrajectoryWriter::save(core::ArchiveWriter& out) const {
  out.section("trajectory");
  out.put(file_.flush_position());
}

void TrajectoryWriter::restore(core::ArchiveReader& in) {
  in.expect_section("trajectory");
  file_.resume_at(in.get<std::uint64_t>());
}

void TrajectoryWriter::observe(const engine::Simulation& sim) {
  const auto& p = sim.particles();
  auto row = [&](std::uint32_t i) {
    const core::Vec3 v = sim.velocity(i), w = sim.angular_velocity(i);
    file_.stream() << fmt::format(
        "{:.9g},{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},"
        "{:.12g},{:.12g},{:.12g}\n",
        sim.time(), p.id[i], p.x[i].x, p.x[i].y, p.x[i].z, v.x, v.y, v.z, w.x, w.y, w.z);
  };
  if (!ids_) {
    // Every particle there is, by id (slots change with re-orders and removals).
    all_.resize(p.size());
    for (std::uint32_t i = 0; i < p.size(); ++i) all_[i] = i;
    std::sort(all_.begin(), all_.end(), [&](auto a, auto b) { return p.id[a] < p.id[b]; });
    for (std::uint32_t i : all_) row(i);
    return;
  }
  // Slots change when particles are removed or re-ordered: find each id's slot.
  slots_.build(p);
  for (std::uint32_t id : *ids_) {
    std::uint32_t i;
    if (slots_.find(id, i)) row(i);  // else it has left
  }
}

void TrajectoryWriter::finish(const engine::Simulation&) { file_.commit(); }

}  // namespace talus::output
