// Bad states during a run are caught in the step they happen, naming the particles, the
// place and the time: an overlap beyond simulation.max_overlap, a non-finite state.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support.hpp"
#include "talus/core/error.hpp"

using namespace talus;

namespace {

std::string run_until_error(sim::Simulation& s, int steps) {
  try {
    for (int n = 0; n < steps; ++n) s.step();
  } catch (const core::SimulationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RunChecks, TooDeepAnOverlapStopsTheRun) {
  // 2 mm beads closing at 20 m/s: Hertz theory gives a peak overlap of about 27 % of the
  // diameter, beyond the default limit of 20 %.
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-7);
  s.add_particle({0, 0, 0.001, {-0.0011, 0, 0}, {10.0, 0, 0}, {}});
  s.add_particle({0, 0, 0.001, {0.0011, 0, 0}, {-10.0, 0, 0}, {}});
  const std::string msg = run_until_error(s, 20000);
  EXPECT_NE(msg.find("particles 0 and 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("max_overlap = 0.2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
  // Caught in the step it happened: the overlap just crossed the limit.
  const double overlap = 0.002 - (s.particles().x[1].x - s.particles().x[0].x);
  EXPECT_GT(overlap / 0.002, 0.2);
  EXPECT_LT(overlap / 0.002, 0.2 + 20.0 * 1e-7 / 0.002);
}

TEST(RunChecks, AGentleImpactRunsThrough) {
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-6);
  s.add_particle({0, 0, 0.001, {-0.0011, 0, 0}, {0.5, 0, 0}, {}});
  s.add_particle({0, 0, 0.001, {0.0011, 0, 0}, {-0.5, 0, 0}, {}});
  EXPECT_EQ(run_until_error(s, 2000), "");
}

TEST(RunChecks, ANonFiniteStateIsCaught) {
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-6,
                          {0.0, 0.0, std::numeric_limits<double>::quiet_NaN()});
  s.add_particle({0, 0, 0.001, {0, 0, 0}, {}, {}});
  const std::string msg = run_until_error(s, 2);
  EXPECT_NE(msg.find("particle 0 has a non-finite"), std::string::npos) << msg;
}

TEST(RunChecks, WallOverlapIsNamed) {
  std::vector<geometry::Wall> walls{test::floor_wall()};
  walls[0].name = "floor";
  auto s = test::make_sim(test::glass_table(0.9, 0.3), walls, 1e-7);
  s.add_particle({0, 0, 0.001, {0, 0, 0.00101}, {0, 0, -15.0}, {}});
  const std::string msg = run_until_error(s, 20000);
  EXPECT_NE(msg.find("particle 0 and wall 'floor'"), std::string::npos) << msg;
}
