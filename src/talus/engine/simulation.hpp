#pragma once
// The simulation: particles, walls, the mixed pair table, neighbour lists and contact
// history, and the time step. Observers read it through a const reference; only the step
// and the explicit updaters (add, remove) change it.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "talus/core/archive.hpp"
#include "talus/core/comm.hpp"

#include "talus/contact/contact_store.hpp"
#include "talus/contact/force_loops.hpp"
#include "talus/contact/pair_table.hpp"
#include "talus/engine/domain.hpp"
#include "talus/engine/phase_timer.hpp"
#include "talus/geometry/wall.hpp"
#include "talus/integrate/velocity_verlet.hpp"
#include "talus/neighbor/cell_grid.hpp"
#include "talus/neighbor/periodic_box.hpp"
#include "talus/neighbor/verlet_list.hpp"
#include "talus/neighbor/wall_candidates.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::engine {

using core::Vec3;

struct StepContext {
  std::uint64_t step = 0;
  double time = 0.0;  // s
  double dt = 0.0;    // s
};

// The pair loop's near skin (contact::PairBuffer), as a fraction of the neighbour skin: it
// looks at the listed pairs closer than this, and at all of them again when some particle has
// moved half of it relative to the flow (bench/README.md).
inline constexpr double kNearSkinFraction = 0.2;

// A contact between two particles at the last step, as observers see it (stresses, contact
// networks): the slots of i and j, the branch vector from i's centre to j's (through the
// periodic image the list names), and the force on i (j gets -force).
struct PairContact {
  std::uint32_t i = 0, j = 0;
  Vec3 branch;  // m
  Vec3 force;   // N
};

// A contact between a particle and a wall at the last step, as observers see it (the wall's
// load, its force network): the particle's slot, the wall and the primitive of it touched,
// the unit normal from the particle's centre towards the wall, the overlap and the force on
// the particle (the wall gets -force).
struct WallContact {
  std::uint32_t i = 0;
  std::uint32_t wall = 0;
  std::uint32_t primitive = 0;
  Vec3 normal;
  double overlap = 0.0;  // m
  Vec3 force;            // N
};

// What a split run's ranks did, for its summary: their count, the axis split, the particles
// each owned at the end, and the imbalance: the largest rank's time on its own work (all but
// its messages and its waits for the others) over the mean.
struct SplitReport {
  int count = 1;
  int axis = 0;
  std::vector<double> particles;
  double imbalance = 1.0;
};

struct Settings {
  double time_step = 0.0;  // s
  Vec3 gravity;            // m/s^2
  double skin = 0.0;       // neighbour skin, m
  // The run stops when an overlap exceeds this fraction of the smaller diameter: the contact
  // law no longer describes such a state (a time step too large, contacts too fast).
  double max_overlap = 0.2;
  neighbor::PeriodicBox box;  // periodic axes (none by default)
  // A particle whose centre leaves this box (along the axes that are not periodic) stops the
  // run: it has tunnelled through a wall or been flung off. Off when domain_lo == domain_hi.
  Vec3 domain_lo;
  Vec3 domain_hi;
  // Every this many neighbour rebuilds the particles are re-ordered in cell order, so that
  // particles close in space are close in memory (0: never, slots stay as added).
  std::size_t reorder_every = 0;
};

class Simulation {
 public:
  Simulation(contact::PairTable table, std::vector<geometry::Wall> walls, Settings settings);

  std::uint32_t add_particle(const state::ParticleInit& p);
  // Adds particles in order (an insertion's). In a split run every rank must add the same ones
  // at the same step: each keeps those in its slab, with the ids one process would give them,
  // and the ghosts are made again at the next step.
  void add_particles(std::span<const state::ParticleInit> ps);
  // Removes the particles whose flag is set; their contact history goes with them. Returns
  // each slot's slot after (state::ParticleStore::slots_after_removal), for whoever keeps
  // particles by slot.
  const std::vector<std::uint32_t>& remove_particles(const std::vector<char>& flag);

  // Removes a wall from the next step on (a gate opening).
  void deactivate_wall(std::size_t w);
  // Gravity from the next step on (a periodic fill settles under gravity normal to its base,
  // then flows under the tilted one). The forces of the step just taken keep the old one: the
  // half kick they are due is the old step's. Not checkpointed: whoever sets it sets it again
  // after a restore.
  void set_gravity(const Vec3& g) { settings_.gravity = g; }

  // Splits the domain over the ranks of `comm` (engine/domain.hpp), before the first step or
  // after a restore, every rank having built (or restored) the same simulation: each then
  // keeps its own particles and the ghosts of the others'. Along `axis`, or else the axis of the
  // largest extent (the box's along a periodic axis, the particles' elsewhere). The particles can
  // no longer be added; each rank may remove its own.
  void split_over(core::Comm& comm, std::optional<int> axis = std::nullopt);
  // The domain a split run has, or nullptr.
  const Domain* domain() const { return domain_.get(); }
  // This rank's own particles, slots [0, owned_count()); its ghosts follow them. All of them
  // in a run that is not split.
  std::size_t owned_count() const { return domain_ ? owned_ : particles_.size(); }
  // Of those, the ones that move: what a particle-step counts.
  std::size_t mobile_count() const { return domain_ ? owned_mobile_ : particles_.mobile_count(); }

  // Whether `b` holds on some rank of a split run (b itself in one that is not).
  bool any_rank(bool b) const;
  // The values summed, or their maxima taken, element by element, over the ranks of a split
  // run (left as they are in one that is not).
  void sum_over_ranks(std::span<double> values) const;
  void max_over_ranks(std::span<double> values) const;
  // A split run's report of its ranks (every rank must ask at the same step).
  SplitReport split_report() const;
  // Every rank's own particles for which keep(particles(), slot) holds, on every rank, in id
  // order, with their velocities and spins at the step in v and w: what a measurement of the
  // whole flow (a monitor's slab, the fill's surface) reads in a split run. Every rank must
  // call it at the same step.
  template <class Keep>
  state::ParticleStore gather_particles(Keep&& keep) const {
    return gathered(packed(keep), false);
  }
  // The same at rank 0 only (the others get none): what rank 0 writes to a file.
  template <class Keep>
  state::ParticleStore gather_particles_at_root(Keep&& keep) const {
    return gathered(packed(keep), true);
  }
  // The contacts of the last step that are this rank's to count: those of its own particles,
  // a pair with a ghost when the own particle's id is the lower (the ghost's owner counts the
  // others). All of them in a run that is not split.
  std::size_t own_contact_count() const;

  // Advances one time step.
  void step();

  StepContext context() const { return {step_, time_, settings_.time_step}; }
  double time() const { return time_; }
  std::uint64_t step_count() const { return step_; }
  const Settings& settings() const { return settings_; }
  // The particles. Their velocities v and angular velocities w are stored half a kick behind
  // between steps (integrate/velocity_verlet.hpp): read them at the step through velocity and
  // angular_velocity.
  const state::ParticleStore& particles() const { return particles_; }
  core::Vec3 velocity(std::size_t i) const {
    return kicks_behind_ ? integrate::velocity_at_step(particles_, settings_.time_step, i)
                         : particles_.v[i];
  }
  core::Vec3 angular_velocity(std::size_t i) const {
    return kicks_behind_ ? integrate::spin_at_step(particles_, settings_.time_step, i)
                         : particles_.w[i];
  }
  const contact::PairTable& pair_table() const { return table_; }
  const std::vector<geometry::Wall>& walls() const { return walls_; }
  bool wall_active(std::size_t w) const { return wall_active_[w]; }
  const neighbor::VerletList& neighbor_list() const { return list_; }
  const std::vector<Vec3>& pair_history() const { return history_.pair_history(); }
  const neighbor::WallCandidates& wall_candidates() const { return wall_cand_; }
  const std::vector<Vec3>& wall_history() const { return history_.wall_history(); }
  const PhaseTimes& phase_times() const { return times_; }
  PhaseTimes& phase_times() { return times_; }
  std::size_t contact_count() const { return contacts_; }
  std::size_t listed_pair_count() const { return list_.pair_count(); }
  double max_overlap_ratio() const { return max_overlap_ratio_; }
  std::size_t neighbor_builds() const { return list_.builds(); }
  // f(PairContact) for every contact between particles that the last step's forces came from,
  // in list order (after a removal, the surviving ones by their new slots).
  template <class F>
  void for_each_pair_contact(F&& f) const {
    pair_buffer_.for_each_contact([&](std::uint32_t k, const Vec3& force) {
      const std::uint32_t i = list_.owner[k], j = list_.second[k];
      Vec3 d = particles_.x[j] - particles_.x[i];
      if (list_box_.any()) d += shifts_[list_.image[k]];
      f(PairContact{i, j, d, force});
    });
  }

  // f(WallContact) for every contact with a wall that the last step's forces came from, in
  // candidate order (wall by wall; after a removal, the surviving ones by their new slots).
  template <class F>
  void for_each_wall_contact(F&& f) const {
    wall_buffer_.for_each_contact([&](std::uint32_t e, std::uint32_t i, const Vec3& normal,
                                      double overlap, const Vec3& force) {
      f(WallContact{i, wall_cand_.wall[e], wall_cand_.primitive[e], normal, overlap, force});
    });
  }

  // Builds the lists and computes the forces of the current state, so that the first half
  // kick uses them; step() calls it when needed. Springs are not advanced by it.
  void prepare();
  // Rebuilds the neighbour lists now, carrying the contact history over.
  void rebuild_neighbors();
  // Finds the wall candidates again (the pair list holding), carrying their springs over.
  void rebuild_wall_candidates();

  // The whole dynamic state (particles, springs, lists' reference positions, gates, step and
  // time) for a checkpoint. A simulation built from the same case and restored continues bit
  // for bit as the saved one would have: the lists are rebuilt from the positions they were
  // built from, so they come out exactly as they were. restore throws ArchiveError when the
  // archive does not fit this simulation.
  //
  // A split run's ranks save together (every rank must call save at the same step): rank 0's
  // archive gets the whole state in one process's format, its particles in id order and its
  // lists to be built again, which a run on any number of ranks restores (and then splits);
  // the other ranks' archives get nothing.
  void save(core::ArchiveWriter& out) const;
  void restore(core::ArchiveReader& in);

 private:
  void save_split(core::ArchiveWriter& out) const;
  // This rank's own particles for which keep(particles(), slot) holds, packed.
  template <class Keep>
  core::Bytes packed(Keep& keep) const {
    core::Bytes mine;
    for (std::size_t i = 0; i < owned_count(); ++i) {
      if (keep(particles_, i)) particles_.pack(i, mine);
    }
    return mine;
  }
  // The particles packed in `mine` on every rank, gathered on every rank or at rank 0 only
  // (gather_particles, gather_particles_at_root).
  state::ParticleStore gathered(const core::Bytes& mine, bool at_root) const;
  void build_pair_list();
  void find_wall_candidates();
  void reorder_particles();
  // The forces of the step; returns its largest overlap ratio. `spread`: how far any particle
  // may have moved since the last call from `common`, the flow's displacement (infinity:
  // unknown).
  double compute_forces(double spring_dt, double spread, Vec3 common);
  // A drift's figures over every rank (`any`: this rank has particles).
  core::Spread global_spread(core::Spread s, bool any) const;
  // Every this many neighbour rebuilds a split run's cuts follow the particles.
  static constexpr std::size_t kBalanceEvery = 10;
  // Where the state check wants the particles (Settings::domain_lo, domain_hi).
  integrate::Bounds domain_bounds() const;
  // Throws SimulationError, naming the particle(s), position and time, on a non-finite
  // position, velocity or force or one outside the domain (as integrate::count_bad_state
  // counted them), or on an overlap beyond settings_.max_overlap.
  void check_state(const integrate::BadState& counts, double step_overlap) const;

  std::vector<std::uint32_t> slot_after_;  // of the last removal
  std::vector<std::uint32_t> kept_;        // scratch: the pairs or candidates a removal keeps
  contact::PairTable table_;
  std::vector<geometry::Wall> walls_;
  std::vector<char> wall_active_;
  Settings settings_;
  // The periodic axes the lists see: the box's, less a split axis (its ghosts are images).
  neighbor::PeriodicBox list_box_;
  state::ParticleStore particles_;
  std::unique_ptr<Domain> domain_;
  std::size_t owned_ = 0, owned_mobile_ = 0;  // with a domain
  // The ghosts were dropped (particles added): none to update until they are made again.
  bool ghosts_dropped_ = false;

  neighbor::VerletList list_;
  neighbor::CellGrid order_grid_;  // for reorder_particles
  std::array<Vec3, 27> shifts_{};
  contact::PairBuffer pair_buffer_;
  contact::WallBuffer wall_buffer_;
  neighbor::WallCandidates wall_cand_;
  contact::ContactStore history_;  // the pair and wall springs, and what carries them by key

  // The centre of the last drift's velocities: the next drift's spread is measured about it.
  Vec3 drift_centre_;
  std::uint64_t step_ = 0;
  double time_ = 0.0;
  // The time the walls are where they are for the forces and the wall candidates: the new
  // time in a step (the forces are those of the new positions), else the current one.
  double wall_time_ = 0.0;
  bool prepared_ = false;
  bool topology_changed_ = true;
  // Whether the second half kicks of the velocities and angular velocities are still to come
  // (after every step).
  bool kicks_behind_ = false;
  std::size_t contacts_ = 0;
  double max_overlap_ratio_ = 0.0;
  PhaseTimes times_;
};

}  // namespace talus::engine
