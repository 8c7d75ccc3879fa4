// Rolling resistance: a sphere rolling on a plane under a constant directional torque
// mu_r R |F_n| decelerates at a = (5/7) mu_r g (rolling without slip, I = 2/5 m R^2), and
// with mu_r = 0 it rolls on at constant speed.

#include <gtest/gtest.h>

#include <vector>

#include "support.hpp"

using namespace talus;

namespace {

// Least-squares slope of v_x against time over [t0, t1].
double deceleration(double mu_r) {
  const double r = 0.0015, g = 9.81, v0 = 0.1;
  std::vector<geometry::Wall> walls{test::floor_wall()};
  auto s = test::make_sim(test::glass_table(0.5, 0.5, mu_r), walls, 1e-5, {0, 0, -g});
  // Start resting on the plane at the Hertz equilibrium overlap, rolling without slip.
  s.add_particle({0, 0, r, {0, 0, r - 2.0e-6}, {v0, 0, 0}, {0, v0 / r, 0}});
  double st = 0, sv = 0, stt = 0, stv = 0;
  int n = 0;
  while (s.time() < 0.15) {
    s.step();
    if (s.time() > 0.02) {
      const double t = s.time(), v = s.velocity(0).x;
      st += t;
      sv += v;
      stt += t * t;
      stv += t * v;
      ++n;
    }
  }
  return -(n * stv - st * sv) / (n * stt - st * st);
}

}  // namespace

TEST(RollingResistance, ConstantTorqueDeceleratesAtFiveSeventhsMuRG) {
  for (double mu_r : {0.02, 0.05}) {
    const double expect = 5.0 / 7.0 * mu_r * 9.81;
    EXPECT_NEAR(deceleration(mu_r), expect, 0.02 * expect) << "mu_r = " << mu_r;
  }
}

TEST(RollingResistance, WithoutItASphereRollsOn) { EXPECT_NEAR(deceleration(0.0), 0.0, 1e-3); }
