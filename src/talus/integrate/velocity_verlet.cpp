#include "talus/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "talus/core/vec3_quads.hpp"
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

// The half kick of particles [i, i + 4), as quads (core/vec3_quads.hpp): the same bits as
// kick(i) for each. Returns their new velocities. (Inlined, or the quads would go through
// memory to a function compiled for no vector unit at all.)
[[gnu::always_inline]] inline core::Quad kick_quad(const HalfKick& kick, std::size_t i) {
  using core::load_lanes;
  using core::load_quad;
  const core::Lanes h = core::splat(kick.h);
  const core::Quad v = load_quad(kick.v + i) +
                       load_quad(kick.f + i) * core::spread(h * load_lanes(kick.inv_mass + i));
  const core::Quad w = load_quad(kick.w + i) +
                       load_quad(kick.t + i) * core::spread(h * load_lanes(kick.inv_inertia + i));
  core::store_quad(kick.v + i, v);
  core::store_quad(kick.w + i, w);
  return v;
}

// The check's counts per lane, four particles at a time, and then one by one. A sum is finite
// exactly when all its terms are (barring overflow, also caught), and a finite s is the one
// with s - s == 0. No branch.
class BadLanes {
 public:
  explicit BadLanes(const Bounds& b)
      : lo_(b.lo), hi_(b.hi), lo4_(core::repeat(b.lo)), hi4_(core::repeat(b.hi)) {}
  [[gnu::always_inline]] void add(const core::Quad& x, const core::Quad& v, const core::Quad& f) {
    core::Lanes s = {0.0, 0.0, 0.0, 0.0};
    for (int k = 0; k < 3; ++k) {
      s += x.part[k] + v.part[k] + f.part[k];
      outside_ -= (x.part[k] < lo4_.part[k]) + (x.part[k] > hi4_.part[k]);
    }
    non_finite_ -= s - s != 0.0;
  }
  void add(const core::Vec3& x, const core::Vec3& v, const core::Vec3& f) {
    const double s = x.x + x.y + x.z + v.x + v.y + v.z + f.x + f.y + f.z;
    tail_.non_finite += !(s - s == 0.0);
    tail_.outside += (x.x < lo_.x) + (x.x > hi_.x) + (x.y < lo_.y) + (x.y > hi_.y) + (x.z < lo_.z) +
                     (x.z > hi_.z);
  }
  BadState counts() const {
    BadState c = tail_;
    for (int l = 0; l < 4; ++l) {
      c.non_finite += static_cast<std::uint64_t>(non_finite_[l]);
      c.outside += static_cast<std::uint64_t>(outside_[l]);
    }
    return c;
  }

 private:
  core::Vec3 lo_, hi_;
  core::Quad lo4_, hi4_;
  core::LaneBits non_finite_ = {0, 0, 0, 0}, outside_ = {0, 0, 0, 0};
  BadState tail_;
};

TALUS_VECTOR_CLONES BadState check_block(const core::Vec3* x, const core::Vec3* v,
                                         const core::Vec3* f, const Bounds b, std::size_t lo,
                                         std::size_t hi) {
  BadLanes bad(b);
  std::size_t i = lo;
  for (; i + core::kQuad <= hi; i += core::kQuad)
    bad.add(core::load_quad(x + i), core::load_quad(v + i), core::load_quad(f + i));
  for (; i < hi; ++i) bad.add(x[i], v[i], f[i]);
  return bad.counts();
}

// (The kick by value: the compiler then knows that the stores through its pointers do not move
// them, and need not load them again after each.)
TALUS_VECTOR_CLONES BadState kick_check_block(const HalfKick kick, const core::Vec3* x,
                                              const Bounds b, std::size_t lo, std::size_t hi) {
  BadLanes bad(b);
  std::size_t i = lo;
  for (; i + core::kQuad <= hi; i += core::kQuad) {
    const core::Quad v = kick_quad(kick, i);
    bad.add(core::load_quad(x + i), v, core::load_quad(kick.f + i));
  }
  for (; i < hi; ++i) {
    kick(i);
    bad.add(x[i], kick.v[i], kick.f[i]);
  }
  return bad.counts();
}

// The counts of body(lo, hi) over blocks of [first, last), joined.
template <class Body>
BadState counted_in_blocks(std::size_t first, std::size_t last, Body&& body) {
  const std::size_t n = last - first;
  BadState block[64];  // per block (64 threads at the most here)
  const std::size_t blocks = core::in_blocks(n, std::min(core::team_for(n, kTeamMin), 64),
                                             [&](std::size_t t, std::size_t lo, std::size_t hi) {
                                               block[t] = body(first + lo, first + hi);
                                             });
  BadState all;
  for (std::size_t t = 0; t < blocks; ++t) all += block[t];
  return all;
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

// The same two for four lanes at once.
[[gnu::always_inline]] inline core::LaneBits norm2_bits(core::Lanes x, core::Lanes y,
                                                        core::Lanes z) {
  return std::bit_cast<core::LaneBits>(x * x + y * y + z * z) & INT64_MAX;
}
[[gnu::always_inline]] inline core::LaneBits ordered_bits(core::Lanes d) {
  const auto b = std::bit_cast<core::LaneBits>(d);
  return b ^ ((b >> 63) & INT64_MAX);
}

// One block's drift, in ordered bits: the largest |v|^2 and |v - centre|^2, and the lowest and
// highest velocity component along each axis.
struct DriftBits {
  std::int64_t most = 0, spread = 0;
  std::int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX};
  std::int64_t hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};

  // A velocity (or box of them) of |v|^2 bits v2 and |v - centre|^2 bits off2, between lo
  // and hi along each axis.
  void add(std::int64_t v2, std::int64_t off2, const std::int64_t (&vlo)[3],
           const std::int64_t (&vhi)[3]) {
    most = std::max(most, v2);
    spread = std::max(spread, off2);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], vlo[a]);
      hi[a] = std::max(hi[a], vhi[a]);
    }
  }
  void add(const DriftBits& o) { add(o.most, o.spread, o.lo, o.hi); }
};

// The kick and drift of particles [lo, hi), four at a time as quads, the drift's figures kept
// per lane and joined at the end.
TALUS_VECTOR_CLONES DriftBits kick_drift_block(const HalfKick kick, core::Vec3* x, double dt,
                                               core::Vec3 centre, std::size_t lo, std::size_t hi) {
  using core::LaneBits;
  using core::Lanes;
  const Lanes step = core::splat(dt);
  const Lanes cx = core::splat(centre.x), cy = core::splat(centre.y), cz = core::splat(centre.z);
  LaneBits most = {0, 0, 0, 0}, spread = most;
  const LaneBits none_lo = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX},
                 none_hi = {INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN};
  LaneBits vlo[3] = {none_lo, none_lo, none_lo}, vhi[3] = {none_hi, none_hi, none_hi};
  std::size_t i = lo;
  for (; i + core::kQuad <= hi; i += core::kQuad) {
    const core::Quad v = kick_quad(kick, i);
    core::store_quad(x + i, core::load_quad(x + i) + v * core::Quad{{step, step, step}});
    const core::QuadAxes u = core::axes(v);
    most = core::max_bits(most, norm2_bits(u.x, u.y, u.z));
    spread = core::max_bits(spread, norm2_bits(u.x - cx, u.y - cy, u.z - cz));
    const LaneBits k[3] = {ordered_bits(u.x), ordered_bits(u.y), ordered_bits(u.z)};
    for (int a = 0; a < 3; ++a) {
      vlo[a] = core::min_bits(vlo[a], k[a]);
      vhi[a] = core::max_bits(vhi[a], k[a]);
    }
  }
  DriftBits d;
  for (int l = 0; l < 4; ++l)
    d.add(most[l], spread[l], {vlo[0][l], vlo[1][l], vlo[2][l]}, {vhi[0][l], vhi[1][l], vhi[2][l]});
  for (; i < hi; ++i) {
    kick(i);
    const core::Vec3 v = kick.v[i];
    x[i] += v * dt;
    const std::int64_t k[3] = {ordered_bits(v.x), ordered_bits(v.y), ordered_bits(v.z)};
    d.add(norm2_bits(v), norm2_bits(v - centre), k, k);
  }
  return d;
}

}  // namespace

BadState count_bad_state(const state::ParticleStore& p, const Bounds& b, std::size_t first,
                         std::size_t last) {
  return counted_in_blocks(first, last, [&](std::size_t lo, std::size_t hi) {
    return check_block(p.x.data(), p.v.data(), p.f.data(), b, lo, hi);
  });
}

BadState half_kick(state::ParticleStore& p, double dt, const Bounds& b) {
  const HalfKick kick(p, dt);
  return counted_in_blocks(std::size_t{0}, p.size(), [&](std::size_t lo, std::size_t hi) {
    return kick_check_block(kick, p.x.data(), b, lo, hi);
  });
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
  for (std::size_t t = 0; t < blocks; ++t) all.add(block[t]);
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
