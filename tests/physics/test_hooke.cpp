// The linear spring-dashpot (contact model "hooke") against the damped harmonic oscillator it
// is (Silbert et al. 2001; LAMMPS hooke/history), sphere-sphere and sphere-wall:
// - the realised restitution equals the input at every impact speed (the damping ratio is
//   chosen for that: e = exp(-pi zeta / sqrt(1 - zeta^2))), within 0.5 %;
// - the contact lasts t_c = pi / sqrt(k_n/m* - (c_n/2m*)^2) at every speed, within 1 %;
// - an elastic impact reaches delta_max = v0 sqrt(m*/k_n), within 1 %;
// - gross sliding gives the rigid-body Coulomb result, v_t' = v_t - mu (1 + e) v_n and
//   w' = (5/2) mu (1 + e) v_n / R, within 1 %.
// The time step resolves each contact with about 900 steps: the dashpot's force starts at the
// first touch, and the part of a step it misses there is an error of about
// 2 zeta omega_0 dt / (1 + e) in the restitution, here under 0.2 % for e = 0.3.

#include <gtest/gtest.h>

#include <cmath>

#include "impact.hpp"
#include "talus/core/constants.hpp"

using namespace talus;

namespace {
constexpr double kR = 0.001;    // a 2 mm bead
constexpr double kK = 1000.0;   // k_n, N/m
constexpr double kDt = 2.5e-7;  // s
const double kMass = core::sphere_mass(kR, 2500.0);

double contact_time(double m_eff, double e) {
  const double zeta = contact::linear_damping_ratio(e);
  const double c_n = 2.0 * zeta * std::sqrt(m_eff * kK);
  return core::kPi / std::sqrt(kK / m_eff - (c_n / (2.0 * m_eff)) * (c_n / (2.0 * m_eff)));
}
}  // namespace

class HookeRestitution : public ::testing::TestWithParam<double> {};

TEST_P(HookeRestitution, SphereSphereRealisesInputAndItsContactTimeAtAllSpeeds) {
  const double e = GetParam();
  const double tc = contact_time(0.5 * kMass, e);
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto r = test::sphere_sphere(test::hooke_glass_table(kK, e, 0.3), v0, kR, kDt);
    EXPECT_NEAR(r.rel_normal_after / v0, e, 0.005 * e) << "e = " << e << ", v0 = " << v0;
    EXPECT_NEAR(r.contact_time, tc, 0.01 * tc) << "e = " << e << ", v0 = " << v0;
  }
}

TEST_P(HookeRestitution, SphereWallRealisesInputAndItsContactTimeAtAllSpeeds) {
  const double e = GetParam();
  const double tc = contact_time(kMass, e);
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto r = test::sphere_wall(test::hooke_glass_table(kK, e, 0.3), v0, 0.0, kR, kDt);
    EXPECT_NEAR(r.rel_normal_after / v0, e, 0.005 * e) << "e = " << e << ", v0 = " << v0;
    EXPECT_NEAR(r.contact_time, tc, 0.01 * tc) << "e = " << e << ", v0 = " << v0;
  }
}

INSTANTIATE_TEST_SUITE_P(Restitutions, HookeRestitution,
                         ::testing::Values(0.3, 0.5, 0.7, 0.9, 0.99, 1.0));

TEST(HookeElastic, MaximumOverlapIsTheOscillatorsAmplitude) {
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto pair = test::sphere_sphere(test::hooke_glass_table(kK, 1.0, 0.3), v0, kR, kDt);
    const double pair_max = v0 * std::sqrt(0.5 * kMass / kK);
    EXPECT_NEAR(pair.max_overlap, pair_max, 0.01 * pair_max) << "v0 = " << v0;
    const auto wall = test::sphere_wall(test::hooke_glass_table(kK, 1.0, 0.3), v0, 0.0, kR, kDt);
    const double wall_max = v0 * std::sqrt(kMass / kK);
    EXPECT_NEAR(wall.max_overlap, wall_max, 0.01 * wall_max) << "v0 = " << v0;
  }
}

TEST(HookeOblique, GrossSlidingGivesRigidBodyCoulombResult) {
  const double e = 0.9, mu = 0.1, r3 = 0.0015;
  for (double vn : {0.1, 0.5}) {
    const double vt = 4.0 * vn;  // well above (7/2) mu (1 + e) v_n: slides throughout
    const auto r = test::sphere_wall(test::hooke_glass_table(kK, e, mu), vn, vt, r3, kDt);
    const double dv_t = mu * (1.0 + e) * vn;
    const double w_expect = 2.5 * mu * (1.0 + e) * vn / r3;
    EXPECT_NEAR(vt - r.v_after.x, dv_t, 0.01 * dv_t) << "vn = " << vn;
    EXPECT_NEAR(r.w_after.y, w_expect, 0.01 * w_expect) << "vn = " << vn;
    EXPECT_NEAR(r.rel_normal_after, e * vn, 0.005 * e * vn) << "vn = " << vn;
  }
}
