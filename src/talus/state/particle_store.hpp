#pragma once
// All particle state as a structure of arrays: one contiguous array per quantity, indexed by
// the particle's current slot. Slots change when particles are removed or re-ordered; the id
// never does, and is what contact history and output refer to.

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "talus/core/archive.hpp"
#include "talus/core/comm.hpp"
#include "talus/core/vec3.hpp"

namespace talus::state {

using core::Vec3;

struct ParticleInit {
  std::uint16_t species = 0;  // index into the case's species (a material and a diameter)
  std::uint16_t material = 0;
  double radius = 0.0;
  Vec3 position;
  Vec3 velocity;
  Vec3 angular_velocity;
  bool fixed = false;  // glued in place (roughness): infinite mass, never moves
};

struct ParticleStore {
  std::vector<std::uint32_t> id;
  std::vector<std::uint16_t> species;
  std::vector<std::uint16_t> material;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inv_mass;  // 0 for a fixed particle
  std::vector<double> inv_inertia;
  std::vector<Vec3> x;  // position, m
  std::vector<Vec3> v;  // velocity, m/s
  std::vector<Vec3> w;  // angular velocity, rad/s
  std::vector<Vec3> f;  // force, N
  std::vector<Vec3> t;  // torque, N m

  std::size_t size() const { return id.size(); }
  bool is_fixed(std::size_t i) const { return inv_mass[i] == 0.0; }
  // Particles that move (all but the fixed ones): what a particle-step counts.
  std::size_t mobile_count() const { return size() - fixed_count_; }

  // Appends a particle of the given density and returns its id (ids are never reused).
  std::uint32_t add(const ParticleInit& p, double density);

  // Removes the particles whose flag is set, keeping the others in their order.
  void remove_flagged(const std::vector<char>& flag);
  // Where each slot's particle is after remove_flagged(flag): its new slot, or kRemoved.
  static constexpr std::uint32_t kRemoved = 0xffffffffu;
  static std::vector<std::uint32_t> slots_after_removal(const std::vector<char>& flag);
  // An array by slot kept by others (positions at a build), after the same removal.
  template <class T>
  static void keep_slots(std::vector<T>& a, std::span<const std::uint32_t> slot_after) {
    std::size_t left = 0;
    for (std::size_t i = 0; i < slot_after.size(); ++i) {
      if (slot_after[i] != kRemoved) a[left++] = a[i];
    }
    a.resize(left);
  }

  // Puts the particles in a new order: slot s takes the particle that was in slot order[s]
  // (order is a permutation of the slots). The old arrays are kept in `scratch_` for the next
  // call, so that re-ordering at every neighbour rebuild allocates nothing.
  void permute(const std::vector<std::uint32_t>& order);

  std::uint32_t next_id() const { return next_id_; }
  // Ids below `next` are taken (a store gathered from a split run's ranks, whose particles
  // removed before had them).
  void reserve_ids(std::uint32_t next) { next_id_ = std::max(next_id_, next); }

  // Particle i's whole state appended to a message, and a particle so sent appended to this
  // store as it was (a particle that changes rank, or a rank's copy of another's, a ghost).
  void pack(std::size_t i, core::Bytes& out) const;
  void append_packed(core::ByteReader& in);
  // Drops the particles in slots [n, size()) (a rank's ghosts, which come after its own).
  void truncate(std::size_t n);

  // The whole store, bit for bit (checkpoints). restore throws ArchiveError on arrays of
  // different lengths.
  void save(core::ArchiveWriter& out) const;
  void restore(core::ArchiveReader& in);

 private:
  // Calls f on every per-particle array (what removal and re-ordering must move together).
  template <class Self, class F>
  static void each_array(Self& self, F&& visit);

  std::uint32_t next_id_ = 0;
  std::size_t fixed_count_ = 0;
  struct Scratch {
    std::vector<std::uint32_t> u32;
    std::vector<std::uint16_t> u16;
    std::vector<double> f64;
    std::vector<Vec3> vec;
  } scratch_;
};

// The slots of a store in the order of their particles' ids: the order one process keeps them
// in until it removes or re-orders any, and the same whatever the rank count.
std::vector<std::uint32_t> slots_by_id(const ParticleStore& p);

// The slot of each id in a store: a table indexed by id while the ids are not much sparser
// than the particles, a sorted list searched otherwise (a long run that removed most of what
// it inserted, or an archive's ids, which are not to be trusted with an allocation).
class SlotIndex {
 public:
  void build(const ParticleStore& p);
  // Sets `slot` and returns true when a particle has this id.
  bool find(std::uint32_t id, std::uint32_t& slot) const {
    if (dense_) {
      if (id >= by_id_.size() || by_id_[id] == kNone) return false;
      slot = by_id_[id];
      return true;
    }
    const auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(id, 0u));
    if (it == sorted_.end() || it->first != id) return false;
    slot = it->second;
    return true;
  }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  bool dense_ = true;
  std::vector<std::uint32_t> by_id_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sorted_;  // (id, slot)
};

}  // namespace talus::state
