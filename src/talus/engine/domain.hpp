#pragma once
// A simulation's domain split over the ranks of a run (MPI) in slabs along one axis, as
// LAMMPS and LIGGGHTS split theirs: each rank owns the particles whose centre lies in its
// slab, and holds copies (ghosts) of the other ranks' particles within the ghost width of it,
// the pair cut-off 2 R_max + skin. A pair that can touch before the next neighbour rebuild
// has at least one particle on a rank, and that rank holds the other too: its own particles'
// forces are then complete. A ghost is moved by its owner, and its position, velocity and
// spin are sent to it at every step (update_ghosts); ownership changes at the rebuilds only,
// when a particle that left its slab goes to its new owner with its contact history
// (migrate), and the ghosts are made again.
//
// Along a periodic axis the slabs wrap round: a ghost of the other end is sent shifted by the
// box length, and the rank's own lists see that axis as closed. The cuts follow the
// particles: balance() places them at equal shares of the particles.

#include <cstdint>
#include <span>
#include <vector>

#include "talus/contact/history.hpp"
#include "talus/core/comm.hpp"
#include "talus/neighbor/periodic_box.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::engine {

class Domain {
 public:
  // Slabs along `axis` of the simulation's box (`box`: its periodic axes and their extent),
  // `ghost_width` the pair cut-off. Throws core::SimulationError when a periodic axis is too
  // short for the rank count (each slab must be two ghost widths wide, so that no rank holds
  // two images of one particle).
  Domain(core::Comm& comm, int axis, const neighbor::PeriodicBox& box, double ghost_width);

  core::Comm& comm() const { return comm_; }
  int rank() const { return comm_.rank(); }
  int ranks() const { return comm_.size(); }
  int axis() const { return axis_; }
  double ghost_width() const { return ghost_width_; }
  // The pair cut-off grew (larger particles were added): the ghosts reach as far, and slabs
  // along a periodic axis too narrow for it are cut evenly again (or the split refused, as by
  // the constructor).
  void widen_ghosts(double width);
  // The box the rank's lists see: the simulation's, less the split axis.
  neighbor::PeriodicBox list_box(const neighbor::PeriodicBox& box) const;
  // The cuts: rank r owns [cuts[r], cuts[r+1]) along the axis (the ends are the box's along a
  // periodic axis, infinite otherwise).
  const std::vector<double>& cuts() const { return cuts_; }
  int owner(double coordinate) const;
  // Whether this rank owns a particle at x (wrapped into the box along a periodic axis).
  bool owns(const core::Vec3& x) const;

  // Places the cuts at equal shares of the particles [0, owned) of every rank, from a
  // histogram of their coordinates along the axis (the same cuts on every rank).
  void balance(const state::ParticleStore& p, std::size_t owned);
  // At the start, every rank holding every particle: keeps this rank's own.
  void keep_own(state::ParticleStore& p) const;
  // Sends every particle outside this rank's slab to its owner, with the saved springs that
  // involve it (pairs and walls, contact/history.hpp), and takes in the particles and springs
  // sent here. A spring that arrives replaces this rank's copy of it. `p` holds the rank's
  // own particles only.
  void migrate(state::ParticleStore& p, std::vector<contact::SavedSpring>& pairs,
               std::vector<contact::SavedSpring>& walls);
  // Appends the ghosts to `p` (which holds the rank's own particles): copies of every other
  // rank's particles within the ghost width of this slab, and remembers which of its own to
  // send to whom at every step.
  void make_ghosts(state::ParticleStore& p);
  // Every step: each ghost's position, velocity and spin from its owner's current ones.
  void update_ghosts(state::ParticleStore& p);
  // This rank's own particles were removed between rebuilds (`slot_after`, as
  // state::ParticleStore::slots_after_removal; `owned` of them left): the ghosts of the others
  // are sent on from their new slots, and those of the removed ones are parked until the
  // ghosts are next made: sent far from everything and from each other, where no list's pair
  // with them can touch, as the removed particle touches nothing. The other ranks' ghost
  // slots stay as they are, so that no message is needed now.
  // `p` still holds them.
  void remove_owned(const state::ParticleStore& p, std::span<const std::uint32_t> slot_after,
                    std::size_t owned);
  std::size_t ghost_count() const { return ghosts_; }

  // How many particles each rank owns, by rank.
  std::vector<double> owned_counts(std::size_t owned) const;

 private:
  void even_periodic_cuts();
  // Ranks whose slab widened by the ghost width holds this coordinate.
  void ranks_near(double c, int& first, int& last) const;

  core::Comm& comm_;
  int axis_ = 0;
  bool periodic_ = false;
  double box_lo_ = 0.0, box_length_ = 0.0;
  double ghost_width_ = 0.0;
  std::vector<double> cuts_;
  // A ghost sent parked (remove_owned): its slot in send_slots_, its coordinate in
  // send_shift_.
  static constexpr std::uint32_t kParked = 0xffffffffu;
  static constexpr double kParkedAt = 1e5;  // m
  // The ghost plan between rebuilds: per rank sent to, the slots sent and their shift along
  // the axis; per rank received from, how many ghosts (one after the other from `owned`).
  std::vector<int> to_, from_;
  std::vector<std::vector<std::uint32_t>> send_slots_;
  std::vector<std::vector<double>> send_shift_;
  std::vector<std::size_t> recv_count_;
  std::size_t owned_ = 0, ghosts_ = 0;
  std::vector<core::Bytes> send_buf_, recv_buf_;
};

}  // namespace talus::engine
