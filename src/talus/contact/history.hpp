#pragma once
// Contact history (the tangential spring xi) in flat arrays parallel to a contact list,
// keyed by stable ids, never by array slot. Before a neighbour rebuild the live springs are
// saved with their keys; after it each is put back where its pair is in the new list, and
// every other pair starts at zero. Pair springs find their place without a search over all
// pairs: the ids give the slots, the lower slot the row, and the row is a few entries long
// (SavedPairs). Wall springs are found through their particle (SavedWalls).
//
// A pair's spring is stored oriented from the lower id to the higher, so a pair whose slots
// swap order between builds keeps its spring: xi_ji = -xi_ij.

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "talus/core/parallel.hpp"
#include "talus/core/vec3.hpp"
#include "talus/neighbor/contact_key.hpp"
#include "talus/neighbor/verlet_list.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::contact {

using core::Vec3;

using neighbor::pair_key;
using neighbor::pair_orientation;

struct SavedSpring {
  std::uint64_t key;
  Vec3 xi;  // in the stored frame
};

// The nonzero springs with their keys.
inline void collect_springs(std::span<const std::uint64_t> keys, std::span<const Vec3> xi,
                            std::vector<SavedSpring>& out) {
  out.clear();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (xi[k] == Vec3{}) continue;
    out.push_back({keys[k], xi[k]});
  }
}

// Pair k's spring, if nonzero, appended to `out` keyed and oriented from the lower id to the
// higher (xi parallel to the list, particle ids by slot `id`). Keys are made only here, for the
// few springs there are, not kept for every listed pair.
inline void add_pair_spring(const neighbor::VerletList& list, std::span<const std::uint32_t> id,
                            std::span<const Vec3> xi, std::size_t k,
                            std::vector<SavedSpring>& out) {
  if (xi[k] == Vec3{}) return;
  const std::uint32_t a = id[list.owner[k]], b = id[list.second[k]];
  out.push_back({pair_key(a, b), xi[k] * pair_orientation(a, b)});
}

// Runs of pair indices, each in list order, the runs one after another.
using PairRuns = std::span<const std::span<const std::uint32_t>>;

// The nonzero springs of a pair list, in list order. Given `among`, the pairs in it only:
// the contacts of the last pair pass (contact::PairBuffer::contacts), a few of the listed
// pairs, when every other listed pair's spring is zero; the same entries, in the same order.
inline void collect_pair_springs(const neighbor::VerletList& list,
                                 std::span<const std::uint32_t> id, std::span<const Vec3> xi,
                                 std::vector<SavedSpring>& out, PairRuns among = {}) {
  out.clear();
  if (among.empty()) {
    for (std::size_t k = 0; k < xi.size(); ++k) add_pair_spring(list, id, xi, k, out);
    return;
  }
  for (std::span<const std::uint32_t> run : among)
    for (std::uint32_t k : run) add_pair_spring(list, id, xi, k, out);
}

// Wall springs across a search for wall candidates (and a re-order, removal or insertion of
// particles with it). A saved spring is found again through its particle: the id in its key
// gives the slot, and a particle has a saved spring for a few walls at most, so the search is
// a few entries long instead of one over all saved keys.
class SavedWalls {
 public:
  // Saves the nonzero springs.
  void save(std::span<const std::uint64_t> keys, std::span<const Vec3> xi) {
    collect_springs(keys, xi, entries_);
  }

  // The springs saved, for a checkpoint, and put back from one.
  const std::vector<SavedSpring>& entries() const { return entries_; }
  std::vector<SavedSpring>& entries() { return entries_; }
  void set_entries(std::vector<SavedSpring> entries) { entries_ = std::move(entries); }

  // Fills xi for the new candidates (particle slots `particle`, keys `keys`): the saved spring
  // where the key matches, else zero. Returns how many saved springs were put back.
  std::size_t restore(const state::ParticleStore& p, std::span<const std::uint32_t> particle,
                      std::span<const std::uint64_t> keys, std::span<Vec3> xi) {
    // The saved springs of each particle, as a chain from its slot.
    slots_.build(p);
    head_.assign(p.size(), kNone);
    next_.resize(entries_.size());
    for (std::size_t s = 0; s < entries_.size(); ++s) {
      std::uint32_t slot;
      if (!slots_.find(static_cast<std::uint32_t>(entries_[s].key & 0xffffffffu), slot)) continue;
      next_[s] = head_[slot];
      head_[slot] = static_cast<std::uint32_t>(s);
    }
    std::size_t put = 0;
    for (std::size_t e = 0; e < keys.size(); ++e) {
      xi[e] = {};
      for (std::uint32_t s = head_[particle[e]]; s != kNone; s = next_[s]) {
        if (entries_[s].key != keys[e]) continue;
        xi[e] = entries_[s].xi;
        ++put;
        break;
      }
    }
    return put;
  }

  std::size_t size() const { return entries_.size(); }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<SavedSpring> entries_;
  state::SlotIndex slots_;
  std::vector<std::uint32_t> head_, next_;
};

// Pair springs across a neighbour rebuild (and a re-order, removal or insertion of particles
// with it).
class SavedPairs {
 public:
  // Saves the nonzero springs of a list, each oriented from the lower id to the higher
  // (collect_pair_springs, `among` as there).
  void save(const neighbor::VerletList& list, std::span<const std::uint32_t> id,
            std::span<const Vec3> xi, PairRuns among = {}) {
    collect_pair_springs(list, id, xi, entries_, among);
  }
  // The springs saved, for a checkpoint, and put back from one.
  const std::vector<SavedSpring>& entries() const { return entries_; }
  std::vector<SavedSpring>& entries() { return entries_; }
  void set_entries(std::vector<SavedSpring> entries) { entries_ = std::move(entries); }

  // Sets xi (parallel to the new list) to the saved spring of each pair that has one, zero
  // elsewhere. A spring whose particle has gone, or whose pair is no longer listed, is dropped.
  // Returns how many were put back.
  std::size_t restore(const state::ParticleStore& p, const neighbor::VerletList& list,
                      std::span<Vec3> xi) {
    std::fill(xi.begin(), xi.end(), Vec3{});
    slots_.build(p);
    // Each saved pair has its own slot in the list: the entries are independent.
    const std::size_t n = entries_.size();
    return core::sum_over<std::size_t>(
        n, core::worth_a_team(n, 4096), [&](std::size_t s) -> std::size_t {
          const SavedSpring& e = entries_[s];
          std::uint32_t a, b;
          if (!slots_.find(static_cast<std::uint32_t>(e.key >> 32), a) ||
              !slots_.find(static_cast<std::uint32_t>(e.key & 0xffffffffu), b))
            return 0;
          // The list holds the pair in row min(a, b); in the stored orientation when the lower
          // id has the lower slot.
          const std::uint32_t row = std::min(a, b), partner = std::max(a, b);
          for (std::uint32_t k = list.first[row]; k < list.first[row + 1]; ++k) {
            if (list.second[k] != partner) continue;
            xi[k] = a < b ? e.xi : -e.xi;
            return 1;
          }
          return 0;
        });
  }

  std::size_t size() const { return entries_.size(); }

 private:
  std::vector<SavedSpring> entries_;
  state::SlotIndex slots_;
};

}  // namespace talus::contact
