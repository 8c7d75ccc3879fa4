// Oblique sphere-wall impacts (PHYSICS.md section 1).
// Gross sliding: the tangential impulse is mu times the normal impulse m (1 + e) v_n, so the
// rigid-body Coulomb result is v_t' = v_t - mu (1 + e) v_n and w' = (5/2) mu (1 + e) v_n / R.
// Sticking: the Mindlin spring stores tangential energy and gives it back. A rigid stick model
// spins the sphere up monotonically to w = (5/7) v_t / R and leaves the contact point at rest;
// with the spring the spin overshoots that, then falls again as the spring unloads (the
// angular acceleration reverses sign), and at moderate incidence the contact point leaves
// moving backwards: the slip velocity reverses sign (Maw, Barber and Fawcett 1976).

#include <gtest/gtest.h>

#include <algorithm>

#include "impact.hpp"

using namespace talus;

namespace {
constexpr double kR = 0.0015;  // a 3 mm bead
}

TEST(ObliqueImpact, GrossSlidingGivesRigidBodyCoulombResult) {
  const double e = 0.9, mu = 0.1;
  for (double vn : {0.1, 0.5}) {
    const double vt = 4.0 * vn;  // well above (7/2) mu (1 + e) v_n: slides throughout
    const auto r = test::sphere_wall(e, mu, vn, vt, kR, 1e-6);
    const double dv_t = mu * (1.0 + e) * vn;
    const double w_expect = 2.5 * mu * (1.0 + e) * vn / kR;
    // 1 %: the spring needs a few steps at first touch to reach the Coulomb limit.
    EXPECT_NEAR(vt - r.v_after.x, dv_t, 0.01 * dv_t) << "vn = " << vn;
    EXPECT_NEAR(r.w_after.y, w_expect, 0.01 * w_expect) << "vn = " << vn;
    EXPECT_NEAR(r.rel_normal_after, e * vn, 0.005 * e * vn);
  }
}

TEST(ObliqueImpact, StickingSpinOvershootsAndUnloads) {
  const double e = 0.9, mu = 0.3, vn = 0.5, vt = 0.05;  // vt << (7/2) mu (1 + e) vn = 1.0
  const auto r = test::sphere_wall(e, mu, vn, vt, kR, 1e-6);
  ASSERT_FALSE(r.spin_history.empty());
  const double w_peak = *std::max_element(r.spin_history.begin(), r.spin_history.end());
  const double w_rigid = 5.0 / 7.0 * vt / kR;
  EXPECT_GT(w_peak, 1.5 * w_rigid);
  EXPECT_GT(r.w_after.y, 0.0);
  EXPECT_LT(r.w_after.y, 0.5 * w_peak);
}

TEST(ObliqueImpact, ModerateIncidenceReversesTheSlipVelocity) {
  const double e = 0.9, mu = 0.3, vn = 0.5, vt = 0.3;
  const auto r = test::sphere_wall(e, mu, vn, vt, kR, 1e-6);
  const double slip_after = r.v_after.x - kR * r.w_after.y;
  EXPECT_LT(slip_after, -0.1 * vt);
}
