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
      path_(file),
      resuming_(resuming),
      ids_(std::move(ids)) {
  if (ids_) {
    sorted_ids_ = *ids_;
    std::sort(sorted_ids_.begin(), sorted_ids_.end());
  }
}

io::AtomicFile* TrajectoryWriter::file(const engine::Simulation& sim) {
  if (file_) return file_.get();
  if (sim.domain() && sim.domain()->rank() != 0) return nullptr;
  file_ = std::make_unique<io::AtomicFile>(path_, !resuming_);
  if (resuming_)
    file_->resume_at(resume_at_);
  else
    file_->stream() << "time,id,x,y,z,vx,vy,vz,wx,wy,wz\n";
  return file_.get();
}

void TrajectoryWriter::save(core::ArchiveWriter& out) const {
  out.section("trajectory");
  out.put(file_ ? file_->flush_position() : resume_at_);
}

void TrajectoryWriter::restore(core::ArchiveReader& in) {
  in.expect_section("trajectory");
  resume_at_ = in.get<std::uint64_t>();
  resuming_ = true;
  if (file_) file_->resume_at(resume_at_);
}

template <class Velocity, class Spin>
void TrajectoryWriter::write_frame(io::AtomicFile& f, double time, const state::ParticleStore& p,
                                   Velocity&& velocity, Spin&& spin) {
  auto row = [&](std::uint32_t i) {
    const core::Vec3 v = velocity(i), w = spin(i);
    f.stream() << fmt::format(
        "{:.9g},{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},"
        "{:.12g},{:.12g},{:.12g}\n",
        time, p.id[i], p.x[i].x, p.x[i].y, p.x[i].z, v.x, v.y, v.z, w.x, w.y, w.z);
  };
  if (!ids_) {
    // Every particle there is, by id (slots change with re-orders and removals).
    for (std::uint32_t i : state::slots_by_id(p)) row(i);
    return;
  }
  // Slots change when particles are removed or re-ordered: find each id's slot.
  slots_.build(p);
  for (std::uint32_t id : *ids_) {
    std::uint32_t i;
    if (slots_.find(id, i)) row(i);  // else it has left
  }
}

void TrajectoryWriter::observe(const engine::Simulation& sim) {
  if (!sim.domain()) {
    write_frame(
        *file(sim), sim.time(), sim.particles(), [&](std::uint32_t i) { return sim.velocity(i); },
        [&](std::uint32_t i) { return sim.angular_velocity(i); });
    return;
  }
  // Every rank's chosen particles, at rank 0 with their velocities at the step.
  const state::ParticleStore chosen =
      sim.gather_particles_at_root([&](const state::ParticleStore& p, std::size_t i) {
        return !ids_ || std::binary_search(sorted_ids_.begin(), sorted_ids_.end(), p.id[i]);
      });
  if (io::AtomicFile* f = file(sim)) {
    write_frame(
        *f, sim.time(), chosen, [&](std::uint32_t i) { return chosen.v[i]; },
        [&](std::uint32_t i) { return chosen.w[i]; });
  }
}

void TrajectoryWriter::finish(const engine::Simulation& sim) {
  if (io::AtomicFile* f = file(sim)) f->commit();
}

}  // namespace talus::output
