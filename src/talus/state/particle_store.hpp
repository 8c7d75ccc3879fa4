#pragma once
// All particle state as a structure of arrays: one contiguous array per quantity, indexed by
// the particle's current slot. Slots change when particles are removed or re-ordered; the id
// never does, and is what contact history and output refer to.

#include <cstdint>
#include <vector>

#include "talus/core/archive.hpp"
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

  // Puts the particles in a new order: slot s takes the particle that was in slot order[s]
  // (order is a permutation of the slots). The old arrays are kept in `scratch_` for the next
  // call, so that re-ordering at every neighbour rebuild allocates nothing.
  void permute(const std::vector<std::uint32_t>& order);

  std::uint32_t next_id() const { return next_id_; }

  // The whole store, bit for bit (checkpoints). restore throws ArchiveError on arrays of
  // different lengths.
  void save(core::ArchiveWriter& out) const;
  void restore(core::ArchiveReader& in);

 private:
  // Calls f on every per-particle array (what removal and re-ordering must move together).
  template <class F>
  void each_array(F&& visit);

  std::uint32_t next_id_ = 0;
  std::size_t fixed_count_ = 0;
  struct Scratch {
    std::vector<std::uint32_t> u32;
    std::vector<std::uint16_t> u16;
    std::vector<double> f64;
    std::vector<Vec3> vec;
  } scratch_;
};

}  // namespace talus::state
