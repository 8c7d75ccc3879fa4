// The kicks and the drift run four particles at a time as quads (core/vec3_quads.hpp) and
// the rest one by one: for every count and every split into threads they give exactly the
// bits of the Vec3 arithmetic of PHYSICS.md section 2, and the drift's figures are those of
// the velocities they drifted with.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <random>

#include "talus/integrate/velocity_verlet.hpp"

using namespace talus;
using core::Vec3;

namespace {

state::ParticleStore random_particles(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  state::ParticleStore p;
  for (std::size_t k = 0; k < n; ++k) {
    state::ParticleInit in;
    in.radius = 1e-3 * (1.0 + 0.2 * u(rng));
    in.position = {u(rng), u(rng), u(rng)};
    in.velocity = {u(rng), u(rng), u(rng)};
    in.angular_velocity = {u(rng) * 50.0, u(rng) * 50.0, u(rng) * 50.0};
    in.fixed = k % 5 == 3;
    p.add(in, 2500.0);
    p.f.back() = Vec3{u(rng), u(rng), u(rng)} * 1e-3;
    p.t.back() = Vec3{u(rng), u(rng), u(rng)} * 1e-7;
  }
  return p;
}

// The half kick particle by particle, with the Vec3 operators.
void reference_kick(state::ParticleStore& p, double dt) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.v[i] += p.f[i] * (0.5 * dt * p.inv_mass[i]);
    p.w[i] += p.t[i] * (0.5 * dt * p.inv_inertia[i]);
  }
}

void expect_same_bits(const std::vector<Vec3>& got, const std::vector<Vec3>& want, const char* what,
                      std::size_t n, int threads) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_TRUE(got[i] == want[i])
        << what << " of particle " << i << " of " << n << ", " << threads << " threads";
}

}  // namespace

TEST(Kicks, GiveTheBitsOfTheVec3ArithmeticForAnyCount) {
  const double dt = 1e-5;
  const Vec3 centre{0.3, -0.2, 0.1};
  const integrate::Bounds box{{-1.5, -2.0, -1.0}, {1.5, 2.0, 1.0}};
  const int threads = omp_get_max_threads();
  // Every remainder of four, with and without a team (whose blocks start anywhere).
  for (std::size_t n : {0u, 1u, 2u, 3u, 4u, 5u, 7u, 8u, 9u, 13u, 1030u, 2051u, 4099u}) {
    for (int t : {1, 2, 3}) {
      omp_set_num_threads(t);
      state::ParticleStore start = random_particles(n, static_cast<unsigned>(n) + 7u);
      if (n > 2) start.x[n / 2].y = std::numeric_limits<double>::infinity();

      state::ParticleStore want = start;
      reference_kick(want, dt);
      for (std::size_t i = 0; i < n; ++i) want.x[i] += want.v[i] * dt;
      state::ParticleStore got = start;
      const integrate::Drift d = integrate::kick_drift(got, dt, centre, false, box);
      expect_same_bits(got.v, want.v, "velocity", n, t);
      expect_same_bits(got.w, want.w, "angular velocity", n, t);
      expect_same_bits(got.x, want.x, "position", n, t);

      double spread2 = 0.0;
      Vec3 lo, hi;
      for (int a = 0; a < 3 && n > 0; ++a) {
        lo[a] = hi[a] = want.v[0][a];
      }
      for (const Vec3& v : want.v) {
        spread2 = std::max(spread2, core::norm2(v - centre));
        for (int a = 0; a < 3; ++a) {
          lo[a] = std::min(lo[a], v[a]);
          hi[a] = std::max(hi[a], v[a]);
        }
      }
      EXPECT_EQ(d.figures.spread2, spread2) << n << " particles, " << t << " threads";
      EXPECT_TRUE(d.figures.lo == lo && d.figures.hi == hi)
          << n << " particles, " << t << " threads";
      // Its check counts what a check of its own would, of the state it made.
      const integrate::BadState alone = integrate::count_bad_state(got, box, 0, n);
      EXPECT_EQ(d.bad.non_finite, alone.non_finite) << n << " particles, " << t << " threads";
      EXPECT_EQ(d.bad.outside, alone.outside) << n << " particles, " << t << " threads";
      EXPECT_EQ(d.bad.non_finite == 0, n <= 2) << n << " particles, " << t << " threads";
      EXPECT_EQ(d.bad.outside == 0, n == 0) << n << " particles, " << t << " threads";

      // The second half kicks wait: velocity_at_step and spin_at_step give them, and
      // half_kick makes them.
      reference_kick(want, dt);
      std::vector<Vec3> v_at(n), w_at(n);
      for (std::size_t i = 0; i < n; ++i) {
        v_at[i] = integrate::velocity_at_step(got, dt, i);
        w_at[i] = integrate::spin_at_step(got, dt, i);
      }
      expect_same_bits(v_at, want.v, "velocity at the step", n, t);
      expect_same_bits(w_at, want.w, "angular velocity at the step", n, t);
      state::ParticleStore caught_up = got;
      integrate::half_kick(caught_up, dt);
      expect_same_bits(caught_up.v, want.v, "velocity after the second half kick", n, t);
      expect_same_bits(caught_up.w, want.w, "angular velocity after the second half kick", n, t);

      // The next step's kick and drift, with the two half kicks.
      reference_kick(want, dt);
      for (std::size_t i = 0; i < n; ++i) want.x[i] += want.v[i] * dt;
      integrate::kick_drift(got, dt, centre, true);
      expect_same_bits(got.v, want.v, "velocity, next step", n, t);
      expect_same_bits(got.w, want.w, "angular velocity, next step", n, t);
      expect_same_bits(got.x, want.x, "position, next step", n, t);
    }
  }
  omp_set_num_threads(threads);
}
