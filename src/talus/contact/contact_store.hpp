#pragma once
// The contact history of a simulation, in one place: the tangential springs of the pairs,
// parallel to the Verlet list's pairs, and of the wall contacts, parallel to the wall
// candidates, with what carries them by key (contact/history.hpp) across a rebuild of the
// lists, a re-order, removal or insertion of particles, and a checkpoint. New contacts start
// at zero.

#include <cstdint>
#include <span>
#include <vector>

#include "talus/contact/history.hpp"
#include "talus/core/archive.hpp"
#include "talus/neighbor/verlet_list.hpp"
#include "talus/neighbor/wall_candidates.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::contact {

class ContactStore {
 public:
  // The springs, for the force loops to update in place.
  std::span<Vec3> pair_springs() { return pair_xi_; }
  std::span<Vec3> wall_springs() { return wall_xi_; }
  const std::vector<Vec3>& pair_history() const { return pair_xi_; }
  const std::vector<Vec3>& wall_history() const { return wall_xi_; }

  // Before the lists change under the springs: the nonzero ones saved by key, while the lists
  // still name their particles. Once: a second call before the next restore keeps what the
  // first saved. `contacts`: the last pair pass's contacts, the only listed pairs whose
  // springs can be nonzero (empty: look at every pair).
  void save_pairs(const neighbor::VerletList& list, std::span<const std::uint32_t> id,
                  PairRuns contacts);
  void save_walls(const neighbor::WallCandidates& cand);
  // After the lists were built anew: each saved spring where its key now is, zero elsewhere.
  // Return how many saved springs found their place.
  std::size_t restore_pairs(const state::ParticleStore& p, const neighbor::VerletList& list);
  std::size_t restore_walls(const state::ParticleStore& p, const neighbor::WallCandidates& cand);
  // After particles left and the lists kept the rest (VerletList and WallCandidates::
  // remove_particles' `kept`, each remaining entry's index before): the springs follow.
  void keep_pairs(std::span<const std::uint32_t> kept) { neighbor::keep_entries(pair_xi_, kept); }
  void keep_walls(std::span<const std::uint32_t> kept) { neighbor::keep_entries(wall_xi_, kept); }

  // Checkpoints: every nonzero spring by key (pairs as save_pairs takes them). A restored
  // store holds them as saved, for restore_pairs and restore_walls once the lists are built.
  void save(core::ArchiveWriter& out, const neighbor::VerletList& list,
            std::span<const std::uint32_t> id, PairRuns contacts,
            const neighbor::WallCandidates& cand) const;
  void restore(core::ArchiveReader& in);
  // The nonzero springs by key, as save writes them, and writes such springs as save does (a
  // split run's checkpoint, gathered from its ranks).
  void springs(const neighbor::VerletList& list, std::span<const std::uint32_t> id,
               PairRuns contacts, const neighbor::WallCandidates& cand,
               std::vector<SavedSpring>& pairs, std::vector<SavedSpring>& walls) const;
  static void write(core::ArchiveWriter& out, const std::vector<SavedSpring>& pairs,
                    const std::vector<SavedSpring>& walls);
  // The springs saved (between save_pairs or save_walls and the restore), for a domain split
  // over ranks to send with the particles that change rank (engine/domain.hpp).
  std::vector<SavedSpring>& saved_pair_springs() { return saved_pairs_.entries(); }
  std::vector<SavedSpring>& saved_wall_springs() { return saved_walls_.entries(); }
  std::size_t saved_pair_count() const { return saved_pairs_.size(); }
  std::size_t saved_wall_count() const { return saved_walls_.size(); }

 private:
  std::vector<Vec3> pair_xi_, wall_xi_;
  SavedPairs saved_pairs_;
  SavedWalls saved_walls_;
  // Whether the springs are in saved_pairs_ / saved_walls_ for the next restore, not in the
  // arrays parallel to the lists (saved before a removal that left the lists' slots naming
  // other particles, or restored from a checkpoint).
  bool pairs_saved_ = false;
  bool walls_saved_ = false;
};

}  // namespace talus::contact
