#include "talus/chute/exit_removal.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "talus/core/error.hpp"
#include "talus/core/records.hpp"

#include "talus/engine/simulation.hpp"

namespace talus::chute {

namespace {

void put_state(core::ArchiveWriter& out, double release_time, const ExitRemoval::Gathered& s) {
  out.section("exit");
  out.put(release_time);
  out.put_vector(s.records);
  out.put_vector(s.escapes);
  out.put_vector(s.recorded_ids);
}

}  // namespace

void ExitRemoval::update(engine::Simulation& sim) {
  const auto& p = sim.particles();
  const double L = chute_.spec().length;
  const double dt = sim.settings().time_step;
  flag_.assign(p.size(), 0);
  choose_watched(sim);
  bool any = false;
  past_exit_.clear();
  for (const std::uint32_t i : watched_) {
    const geometry::Place place = chute_.classify(p.x[i], p.radius[i]);
    if (place == geometry::Place::kInside) continue;
    if (place == geometry::Place::kPastExit) {
      past_exit_.push_back(p.id[i]);
      const bool seen =
          std::find(recorded_ids_.begin(), recorded_ids_.end(), p.id[i]) != recorded_ids_.end();
      if (!seen) {
        // Back to the moment the centre crossed s = L, within this step.
        const core::Vec3 v = sim.velocity(i);
        const double back = v.x > 0.0 ? std::min(dt, (p.x[i].x - L) / v.x) : 0.0;
        ExitRecord r;
        r.time = sim.time() - back - release_time_;
        r.id = p.id[i];
        r.species = p.species[i];
        r.mass = p.mass[i];
        r.radius = p.radius[i];
        r.position = p.x[i] - v * back;
        r.velocity = v;
        r.height = chute_.height_above_base({L, r.position.y, r.position.z});
        records_.push_back(r);
        recorded_ids_.push_back(p.id[i]);
      }
      // Clear of the lip: nothing there can touch it any more.
      if (p.x[i].x > L + 4.0 * p.radius[i] ||
          chute_.height_above_base({L, p.x[i].y, p.x[i].z}) < -4.0 * p.radius[i]) {
        flag_[i] = 1;
        any = true;
        recorded_ids_.erase(std::find(recorded_ids_.begin(), recorded_ids_.end(), p.id[i]));
      }
      continue;
    }
    // Through the wall or past the upper end there is no way out but tunnelling: a numerical
    // failure (time step or speeds), which stops the run. Over the rim a bead may bounce.
    if (place != geometry::Place::kOverRim) {
      const core::Vec3 v = sim.velocity(i);
      throw core::SimulationError(fmt::format(
          "t = {:.9g} s: particle {} left the chute {} at (s, t, n) = ({:.6g}, {:.6g}, {:.6g}) m "
          "with velocity ({:.3g}, {:.3g}, {:.3g}) m/s: it passed through a wall (a time step "
          "too large or contacts too fast)",
          sim.time(), p.id[i],
          place == geometry::Place::kThroughWall ? "through its wall" : "behind its upper end",
          p.x[i].x, p.x[i].y, p.x[i].z, v.x, v.y, v.z));
    }
    escapes_.push_back({sim.time() - release_time_, p.id[i], p.x[i], place});
    flag_[i] = 1;
    any = true;
  }
  if (sim.domain()) {
    // A recorded bead that moved to another rank before clearing the lip is that rank's now
    // (it records it again, and gather() keeps the first record).
    std::erase_if(recorded_ids_, [&](std::uint32_t id) {
      return std::find(past_exit_.begin(), past_exit_.end(), id) == past_exit_.end();
    });
  }
  if (any) {
    // The watched beads keep their places in the list (a bead keeps its margin while the
    // wall candidates hold); the removed ones leave it.
    const std::vector<std::uint32_t>& slot_after = sim.remove_particles(flag_);
    std::size_t out = 0;
    for (const std::uint32_t i : watched_) {
      if (slot_after[i] != state::ParticleStore::kRemoved) watched_[out++] = slot_after[i];
    }
    watched_.resize(out);
  }
}

void ExitRemoval::choose_watched(const engine::Simulation& sim) {
  const auto& p = sim.particles();
  const auto& ref = sim.wall_candidates().at_build;
  const std::size_t build = sim.wall_candidates().builds;
  if (build == watched_at_build_) return;
  watched_.clear();
  // Between two searches for wall candidates every bead stays within their reach of where
  // it was at the first (they are searched again, before this is asked, at the step a bead
  // goes further).
  // A bead with more margin than that cannot leave the inside before the next build. Without
  // the list's positions for these very beads (none built yet, or beads since removed), all
  // are watched for this step alone.
  // A split run's rank watches its own beads, those its wall candidates are found for.
  const std::size_t own = sim.owned_count();
  const bool fresh = ref.size() == own;
  const double reach = sim.wall_candidates().reach;
  for (std::size_t i = 0; i < own; ++i) {
    if (p.is_fixed(i)) continue;
    // A hair more than the reach, for the rounding of margins and displacements.
    if (fresh && chute_.inside_margin(ref[i], p.radius[i]) * (1.0 - 1e-9) > reach) continue;
    watched_.push_back(static_cast<std::uint32_t>(i));
  }
  watched_at_build_ = fresh ? build : kNoBuild;
}

ExitRemoval::Gathered ExitRemoval::gathered(const engine::Simulation& sim) const {
  if (!sim.domain()) return {records_, escapes_, recorded_ids_};
  core::Bytes mine;
  core::append_vector(mine, records_);
  core::append_vector(mine, escapes_);
  core::append_vector(mine, recorded_ids_);
  Gathered all;
  for (const core::Bytes& b : sim.domain()->comm().all_gather(mine)) {
    core::ByteReader in(b);
    in.append_to(all.records);
    in.append_to(all.escapes);
    in.append_to(all.recorded_ids);
  }
  // Of a bead recorded twice (by a rank it left before it cleared the lip, and by the next),
  // the first.
  core::first_of_each_bead(all.records);
  core::sort_by_time(all.escapes);
  std::sort(all.recorded_ids.begin(), all.recorded_ids.end());
  all.recorded_ids.erase(std::unique(all.recorded_ids.begin(), all.recorded_ids.end()),
                         all.recorded_ids.end());
  return all;
}

void ExitRemoval::save_gathered(core::ArchiveWriter& out, const engine::Simulation& sim) const {
  put_state(out, release_time_, gathered(sim));
}

void ExitRemoval::save(core::ArchiveWriter& out) const {
  put_state(out, release_time_, {records_, escapes_, recorded_ids_});
}

void ExitRemoval::restore(core::ArchiveReader& in) {
  watched_at_build_ = kNoBuild;
  in.expect_section("exit");
  in.get(release_time_);
  in.get_vector(records_);
  in.get_vector(escapes_);
  in.get_vector(recorded_ids_);
}

}  // namespace talus::chute
