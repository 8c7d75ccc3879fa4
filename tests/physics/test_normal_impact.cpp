// Normal impacts against theory (PHYSICS.md section 1).
// - The realised restitution equals the input within 0.5 % (the bound) at every
//   impact speed over two decades, sphere-sphere and sphere-wall.
// - For e = 1 the contact duration and the maximum overlap match Hertz theory within 2 %.
// The time step resolves each contact with at least 250 steps, so the integration error
// (second order in dt) is far below these tolerances.

#include <gtest/gtest.h>

#include <cmath>

#include "impact.hpp"
#include "talus/contact/mixing.hpp"
#include "talus/core/constants.hpp"

using namespace talus;

namespace {
constexpr double kR = 0.001;  // a 2 mm bead
const double kYeff = contact::effective_youngs(test::glass(), test::glass());
const double kMass = core::sphere_mass(kR, 2500.0);
}  // namespace

class RestitutionSweep : public ::testing::TestWithParam<double> {};

TEST_P(RestitutionSweep, SphereSphereRealisesInputAtAllSpeeds) {
  const double e = GetParam();
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto r = test::sphere_sphere(e, v0, kR, 1e-6);
    const double realised = r.rel_normal_after / v0;
    EXPECT_NEAR(realised, e, 0.005 * e) << "e = " << e << ", v0 = " << v0;
  }
}

TEST_P(RestitutionSweep, SphereWallRealisesInputAtAllSpeeds) {
  const double e = GetParam();
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto r = test::sphere_wall(e, 0.3, v0, 0.0, kR, 1e-6);
    const double realised = r.rel_normal_after / v0;
    EXPECT_NEAR(realised, e, 0.005 * e) << "e = " << e << ", v0 = " << v0;
  }
}

INSTANTIATE_TEST_SUITE_P(Restitutions, RestitutionSweep,
                         ::testing::Values(0.3, 0.5, 0.7, 0.9, 0.99));

TEST(HertzElastic, SphereSphereDurationAndMaxOverlap) {
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto r = test::sphere_sphere(1.0, v0, kR, 1e-6);
    const double m_eff = 0.5 * kMass, r_eff = 0.5 * kR;
    const double tc = contact::hertz_contact_time(m_eff, r_eff, kYeff, v0);
    const double dmax = contact::hertz_max_overlap(m_eff, r_eff, kYeff, v0);
    EXPECT_NEAR(r.contact_time, tc, 0.02 * tc) << "v0 = " << v0;
    EXPECT_NEAR(r.max_overlap, dmax, 0.02 * dmax) << "v0 = " << v0;
    EXPECT_NEAR(r.rel_normal_after, v0, 1e-4 * v0);
  }
}

TEST(HertzElastic, SphereWallDurationAndMaxOverlap) {
  for (double v0 : {0.01, 0.1, 1.0}) {
    const auto r = test::sphere_wall(1.0, 0.3, v0, 0.0, kR, 1e-6);
    const double tc = contact::hertz_contact_time(kMass, kR, kYeff, v0);
    const double dmax = contact::hertz_max_overlap(kMass, kR, kYeff, v0);
    EXPECT_NEAR(r.contact_time, tc, 0.02 * tc) << "v0 = " << v0;
    EXPECT_NEAR(r.max_overlap, dmax, 0.02 * dmax) << "v0 = " << v0;
  }
}
