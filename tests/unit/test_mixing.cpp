// Mixing rules and derived time scales against hand-computed values for the paper's Table 2
// glass (Y = 5e6 Pa, nu = 0.45, rho = 2500 kg/m^3) and its 2 mm / 3 mm beads.

#include <gtest/gtest.h>

#include "support.hpp"
#include "talus/contact/mixing.hpp"
#include "talus/core/constants.hpp"

using namespace talus;

TEST(Mixing, EffectiveYoungsModulusOfGlassPair) {
  // 1/Y* = 2 (1 - 0.45^2) / 5e6 = 1.595 / 5e6  ->  Y* = 3.1347962e6 Pa
  EXPECT_NEAR(contact::effective_youngs(test::glass(), test::glass()), 3134796.2382445, 1e-6);
}

TEST(Mixing, EffectiveShearModulusOfGlassPair) {
  // 1/G* = 2 * 2 (2 - 0.45)(1 + 0.45) / 5e6 = 8.99 / 5e6  ->  G* = 5.5617353e5 Pa
  EXPECT_NEAR(contact::effective_shear(test::glass(), test::glass()), 556173.52614016, 1e-6);
}

TEST(Mixing, UnlikeMaterialsMixHarmonically) {
  const state::Material steel{"steel", 7800.0, 2e11, 0.3};
  // 1/Y* = (1 - 0.45^2)/5e6 + (1 - 0.09)/2e11
  const double expect = 1.0 / (0.7975 / 5e6 + 0.91 / 2e11);
  EXPECT_NEAR(contact::effective_youngs(test::glass(), steel), expect, 1e-9 * expect);
  EXPECT_DOUBLE_EQ(contact::effective_youngs(test::glass(), steel),
                   contact::effective_youngs(steel, test::glass()));
}

TEST(Mixing, DampingBetaUsesPlusUnderTheRoot) {
  // beta = ln(e) / sqrt(ln(e)^2 + pi^2) (PHYSICS.md corrects the paper's "=")
  EXPECT_NEAR(contact::damping_beta(0.9), -0.033518449105676, 1e-14);
  EXPECT_NEAR(contact::damping_beta(0.5), -0.215453761966247, 1e-14);
  EXPECT_EQ(contact::damping_beta(1.0), 0.0);
}

TEST(Mixing, EffectiveRadiusAndMassOfSmallAndLargeBead) {
  const double m2 = core::sphere_mass(0.001, 2500.0), m3 = core::sphere_mass(0.0015, 2500.0);
  EXPECT_NEAR(m2, 1.0471975511966e-5, 1e-18);
  EXPECT_NEAR(contact::harmonic(0.001, 0.0015), 6.0e-4, 1e-15);
  EXPECT_NEAR(contact::harmonic(m2, m3), 8.0783811092309e-6, 1e-18);
}

TEST(Mixing, PairTableHoldsMixedCoefficients) {
  const contact::PairTable t = test::glass_table(0.9, 0.3, 0.01);
  const auto& c = t.params<contact::HertzMindlin>(0, 0);
  EXPECT_NEAR(c.youngs_eff, 3134796.2382445, 1e-6);
  EXPECT_NEAR(c.shear_eff, 556173.52614016, 1e-6);
  EXPECT_NEAR(c.beta, -0.033518449105676, 1e-14);
  EXPECT_EQ(c.friction, 0.3);
  EXPECT_EQ(c.rolling_friction, 0.01);
}

TEST(Mixing, TimeScalesOfTheSmallBead) {
  // PHYSICS.md section 1: T_R = 1.26e-4 s and t_c(1 m/s) = 2.6e-4 s for 2 mm beads.
  EXPECT_NEAR(contact::rayleigh_time(0.001, test::glass()), 1.2592517245e-4, 1e-12);
  const double m = core::sphere_mass(0.001, 2500.0);
  EXPECT_NEAR(contact::hertz_contact_time(0.5 * m, 0.0005, 3134796.2382445, 1.0), 2.552118691521e-4,
              1e-12);
}
