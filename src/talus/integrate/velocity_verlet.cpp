#include "talus/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "talus/core/vector_clones.hpp"

namespace talus::integrate {

namespace {

// The kicks run over blocks of particles, each block in a function compiled for the wide
// vector units (TALUS_VECTOR_CLONES): the loops are streams over the particle arrays.
constexpr std::size_t kTeamMin = 1024;

// |v|^2 as the bits of a double >= 0, which are ordered as the signed 64-bit integers they
// read as (a NaN, its sign bit cleared, reads as beyond all of them and comes back a NaN):
// an integer maximum vectorises where a double one, with its NaN rules, does not.
std::int64_t norm2_bits(const core::Vec3& u) {
  return std::bit_cast<std::int64_t>(core::norm2(u)) & INT64_MAX;
}

// (TALUS_IVDEP: the particle arrays do not overlap, so GCC need not guard the vector loops
// with overlap checks, which for this many arrays it gives up on.)
TALUS_VECTOR_CLONES void kick_block(const HalfKick& kick, std::size_t lo, std::size_t hi) {
  TALUS_IVDEP
  for (std::size_t i = lo; i < hi; ++i) kick(i);
}

TALUS_VECTOR_CLONES std::int64_t kick_drift_block(const HalfKick& kick, core::Vec3* x, double dt,
                                                  std::size_t lo, std::size_t hi) {
  std::int64_t most = 0;
  TALUS_IVDEP
  for (std::size_t i = lo; i < hi; ++i) {
    kick(i);
    x[i] += kick.v[i] * dt;
    const std::int64_t b = norm2_bits(kick.v[i]);
    most = b > most ? b : most;
  }
  return most;
}

}  // namespace

void half_kick(state::ParticleStore& p, double dt) {
  const HalfKick kick(p, dt);
  core::in_blocks(p.size(), core::team_for(p.size(), kTeamMin),
                  [&](std::size_t, std::size_t lo, std::size_t hi) { kick_block(kick, lo, hi); });
}

double kick_drift(state::ParticleStore& p, double dt) {
  const HalfKick kick(p, dt);
  const int teams = core::team_for(p.size(), kTeamMin);
  std::int64_t block_most[64] = {};  // per block (64 threads at the most here)
  const std::size_t blocks = core::in_blocks(
      p.size(), std::min(teams, 64), [&](std::size_t t, std::size_t lo, std::size_t hi) {
        block_most[t] = kick_drift_block(kick, p.x.data(), dt, lo, hi);
      });
  return std::bit_cast<double>(*std::max_element(block_most, block_most + blocks));
}

}  // namespace talus::integrate
