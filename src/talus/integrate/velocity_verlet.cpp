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

// A double as a signed 64-bit integer of the same order (for all but NaNs): integer minima
// and maxima vectorise where double ones do not.
std::int64_t ordered_bits(double d) {
  const auto b = std::bit_cast<std::int64_t>(d);
  return b ^ ((b >> 63) & INT64_MAX);
}
double from_ordered_bits(std::int64_t k) {
  return std::bit_cast<double>(k ^ ((k >> 63) & INT64_MAX));
}

// One block's drift, in ordered bits: the largest |v|^2 and |v - centre|^2, and the lowest and
// highest velocity component along each axis.
struct DriftBits {
  std::int64_t most = 0, spread = 0;
  std::int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX};
  std::int64_t hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
};

TALUS_VECTOR_CLONES DriftBits kick_drift_block(const HalfKick& kick, core::Vec3* x, double dt,
                                               core::Vec3 centre, std::size_t lo, std::size_t hi) {
  std::int64_t most = 0, spread = 0;
  std::int64_t vlo[3] = {INT64_MAX, INT64_MAX, INT64_MAX},
               vhi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
  TALUS_IVDEP
  for (std::size_t i = lo; i < hi; ++i) {
    kick(i);
    const core::Vec3 v = kick.v[i];
    x[i] += v * dt;
    const std::int64_t b = norm2_bits(v), c = norm2_bits(v - centre);
    most = b > most ? b : most;
    spread = c > spread ? c : spread;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t k = ordered_bits(v[a]);
      vlo[a] = k < vlo[a] ? k : vlo[a];
      vhi[a] = k > vhi[a] ? k : vhi[a];
    }
  }
  DriftBits d;
  d.most = most;
  d.spread = spread;
  for (int a = 0; a < 3; ++a) {
    d.lo[a] = vlo[a];
    d.hi[a] = vhi[a];
  }
  return d;
}

}  // namespace

void half_kick(state::ParticleStore& p, double dt) {
  const HalfKick kick(p, dt);
  core::in_blocks(p.size(), core::team_for(p.size(), kTeamMin),
                  [&](std::size_t, std::size_t lo, std::size_t hi) { kick_block(kick, lo, hi); });
}

Drift kick_drift(state::ParticleStore& p, double dt, core::Vec3 centre) {
  const HalfKick kick(p, dt);
  const int teams = core::team_for(p.size(), kTeamMin);
  DriftBits block[64];  // per block (64 threads at the most here)
  const std::size_t blocks = core::in_blocks(
      p.size(), std::min(teams, 64), [&](std::size_t t, std::size_t lo, std::size_t hi) {
        block[t] = kick_drift_block(kick, p.x.data(), dt, centre, lo, hi);
      });
  // Maxima and minima: the same whatever the blocks.
  DriftBits all;
  for (std::size_t t = 0; t < blocks; ++t) {
    all.most = std::max(all.most, block[t].most);
    all.spread = std::max(all.spread, block[t].spread);
    for (int a = 0; a < 3; ++a) {
      all.lo[a] = std::min(all.lo[a], block[t].lo[a]);
      all.hi[a] = std::max(all.hi[a], block[t].hi[a]);
    }
  }
  Drift d;
  d.most2 = std::bit_cast<double>(all.most);
  d.spread2 = std::bit_cast<double>(all.spread);
  if (p.size() > 0) {
    for (int a = 0; a < 3; ++a) {
      d.lo[a] = from_ordered_bits(all.lo[a]);
      d.hi[a] = from_ordered_bits(all.hi[a]);
    }
  }
  return d;
}

}  // namespace talus::integrate
