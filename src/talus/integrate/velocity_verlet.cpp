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

// kKicks half kicks of particles [i, i + 4), as quads (core/vec3_quads.hpp): the same bits as
// kick.velocity(i) and kick.spin(i) that many times for each. Returns their new velocities.
// (Inlined, or the quads would go through memory to a function compiled for no vector unit at
// all.)
template <int kKicks>
[[gnu::always_inline]] inline core::Quad kick_quad(const HalfKick& kick, std::size_t i) {
  using core::load_lanes;
  using core::load_quad;
  const core::Lanes h = core::splat(kick.h);
  const core::Quad dv = load_quad(kick.f + i) * core::spread(h * load_lanes(kick.inv_mass + i));
  const core::Quad dw = load_quad(kick.t + i) * core::spread(h * load_lanes(kick.inv_inertia + i));
  core::Quad v = load_quad(kick.v + i) + dv;
  core::Quad w = load_quad(kick.w + i) + dw;
  if constexpr (kKicks > 1) {
    v = v + dv;
    w = w + dw;
  }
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

// The half kicks of particles [lo, hi). (The kick by value: the compiler then knows that
// the stores through its pointers do not move them, and need not load them again after each.)
TALUS_VECTOR_CLONES void kick_block(const HalfKick kick, std::size_t lo, std::size_t hi) {
  std::size_t i = lo;
  for (; i + core::kQuad <= hi; i += core::kQuad) kick_quad<1>(kick, i);
  for (; i < hi; ++i) {
    kick.velocity(i);
    kick.spin(i);
  }
}

// What a block's kick and drift found (Drift, before the spread's bits become a double).
struct DriftBits {
  core::SpreadBits spread;
  BadState bad;
  void join(const DriftBits& o) {
    spread.join(o.spread);
    bad.join(o.bad);
  }
};

// The kick and drift of particles [lo, hi), four at a time as quads, with the figures of the
// velocities drifted with and the check of what it made; kKicks half kicks each.
template <int kKicks>
TALUS_VECTOR_CLONES DriftBits kick_drift_block(const HalfKick kick, core::Vec3* x, double dt,
                                               core::Vec3 centre, const Bounds b, std::size_t lo,
                                               std::size_t hi) {
  const core::Lanes step = core::splat(dt);
  core::SpreadLanes spread(centre);
  BadLanes bad(b);
  std::size_t i = lo;
  for (; i + core::kQuad <= hi; i += core::kQuad) {
    const core::Quad v = kick_quad<kKicks>(kick, i);
    const core::Quad moved = core::load_quad(x + i) + v * core::Quad{{step, step, step}};
    core::store_quad(x + i, moved);
    spread.add(v);
    bad.add(moved, v, core::load_quad(kick.f + i));
  }
  for (; i < hi; ++i) {
    for (int k = 0; k < kKicks; ++k) {
      kick.velocity(i);
      kick.spin(i);
    }
    x[i] += kick.v[i] * dt;
    spread.add(kick.v[i]);
    bad.add(x[i], kick.v[i], kick.f[i]);
  }
  return {spread.bits(), bad.counts()};
}

}  // namespace

BadState count_bad_state(const state::ParticleStore& p, const Bounds& b, std::size_t first,
                         std::size_t last) {
  const std::size_t n = last - first;
  return core::joined_over_blocks<BadState>(
      n, core::team_for(n, kTeamMin), [&](std::size_t lo, std::size_t hi) {
        return check_block(p.x.data(), p.v.data(), p.f.data(), b, first + lo, first + hi);
      });
}

void half_kick(state::ParticleStore& p, double dt, std::size_t count) {
  const HalfKick kick(p, dt);
  const std::size_t n = std::min(count, p.size());
  core::in_blocks(n, core::team_for(n, kTeamMin),
                  [&](std::size_t, std::size_t lo, std::size_t hi) { kick_block(kick, lo, hi); });
}

Drift kick_drift(state::ParticleStore& p, double dt, core::Vec3 centre, bool behind,
                 const Bounds& bounds, std::size_t count) {
  const HalfKick kick(p, dt);
  const std::size_t n = std::min(count, p.size());
  const DriftBits all = core::joined_over_blocks<DriftBits>(
      n, core::team_for(n, kTeamMin), [&](std::size_t lo, std::size_t hi) {
        return behind ? kick_drift_block<2>(kick, p.x.data(), dt, centre, bounds, lo, hi)
                      : kick_drift_block<1>(kick, p.x.data(), dt, centre, bounds, lo, hi);
      });
  return {all.spread.figures(), all.bad};
}

core::Vec3 velocity_at_step(const state::ParticleStore& p, double dt, std::size_t i) {
  return kicked(p.v[i], p.f[i], 0.5 * dt * p.inv_mass[i]);
}

core::Vec3 spin_at_step(const state::ParticleStore& p, double dt, std::size_t i) {
  return kicked(p.w[i], p.t[i], 0.5 * dt * p.inv_inertia[i]);
}

}  // namespace talus::integrate
