// Bad states during a run are caught in the step they happen, naming the particles, the
// place and the time: an overlap beyond simulation.max_overlap, a non-finite state, a
// particle outside the domain or through a chute wall.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support.hpp"
#include "talus/chute/exit_removal.hpp"
#include "talus/core/error.hpp"
#include "talus/geometry/chute.hpp"

using namespace talus;

namespace {

std::string run_until_error(engine::Simulation& s, int steps) {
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

TEST(RunChecks, AnOverlapSaysWhetherTheStartTheMaterialOrTheStepIsToBlame) {
  // Too fast: the impact above, in the default glass with gravity on.
  auto fast = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-7, {0, 0, -9.81});
  fast.add_particle({0, 0, 0.001, {-0.0011, 0, 0}, {10.0, 0, 0}, {}});
  fast.add_particle({0, 0, 0.001, {0.0011, 0, 0}, {-10.0, 0, 0}, {}});
  std::string msg = run_until_error(fast, 20000);
  EXPECT_NE(msg.find("too fast for this material and time step"), std::string::npos) << msg;
  // The start: beads placed 30 % into each other (as a dump may place them).
  auto start = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-7);
  start.add_particle({0, 0, 0.001, {0.0, 0, 0}, {}, {}});
  start.add_particle({0, 0, 0.001, {0.0014, 0, 0}, {}, {}});
  msg = run_until_error(start, 10);
  EXPECT_NE(msg.find("in the initial state"), std::string::npos) << msg;
  EXPECT_EQ(start.step_count(), 0u);
  // The material: E = 5 Pa cannot carry a bead's weight. Hertz: m g = (4/3) Y* sqrt(R) d^1.5,
  // with Y* = E / (2 (1 - nu^2)) = 3.13 Pa against a wall of the same material, gives
  // d = 8.45 mm, 423 % of the diameter.
  contact::PairTable soft({state::Material{"soft", 2500.0, 5.0, 0.45}});
  test::set_hertz(soft, 0, 0, 0.9, 0.3);
  auto s = test::make_sim(soft, {test::floor_wall()}, 1e-4, {0, 0, -9.81});
  s.add_particle({0, 0, 0.001, {0, 0, 0.00101}, {}, {}});
  msg = run_until_error(s, 100000);
  EXPECT_NE(msg.find("the material is too soft for its beads"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rest 423 %"), std::string::npos) << msg;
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

// The check runs over four particles at a time and then the rest one by one: a bad particle is
// caught and named wherever it stands among others.
TEST(RunChecks, TheBadParticleIsFoundAmongMany) {
  for (std::uint32_t bad : {0u, 3u, 4u, 6u, 9u, 10u}) {
    auto settings = test::settings(1e-5, {}, 2e-4);
    settings.domain_lo = {-1.0, -1.0, -1.0};
    settings.domain_hi = {1.0, 1.0, 1.0};
    engine::Simulation nan(test::glass_table(0.9, 0.3), {}, settings);
    engine::Simulation out(test::glass_table(0.9, 0.3), {}, settings);
    for (std::uint32_t k = 0; k < 11; ++k) {
      const double x = 0.01 * k;
      const double v = k == bad ? std::numeric_limits<double>::quiet_NaN() : 0.0;
      nan.add_particle({0, 0, 0.001, {x, 0, 0}, {0, v, 0}, {}});
      out.add_particle(
          {0, 0, 0.001, {x, k == bad ? 0.9999 : 0.0, 0}, {0, k == bad ? 50.0 : 0, 0}, {}});
    }
    const std::string named = "particle " + std::to_string(bad) + " ";
    const std::string msg = run_until_error(nan, 2);
    EXPECT_NE(msg.find(named + "has a non-finite"), std::string::npos) << msg;
    const std::string left = run_until_error(out, 2);
    EXPECT_NE(left.find(named + "left the domain"), std::string::npos) << left;
    EXPECT_NE(left.find("y outside [-1, 1]"), std::string::npos) << left;
  }
}

TEST(RunChecks, WallOverlapIsNamed) {
  std::vector<geometry::Wall> walls{test::floor_wall()};
  walls[0].name = "floor";
  auto s = test::make_sim(test::glass_table(0.9, 0.3), walls, 1e-7);
  s.add_particle({0, 0, 0.001, {0, 0, 0.00101}, {0, 0, -15.0}, {}});
  const std::string msg = run_until_error(s, 20000);
  EXPECT_NE(msg.find("particle 0 and wall 'floor'"), std::string::npos) << msg;
}

TEST(RunChecks, AParticleLeavingTheDomainIsCaught) {
  auto settings = test::settings(1e-5, {}, 2e-4);
  settings.domain_lo = {-0.1, -0.1, -0.1};
  settings.domain_hi = {0.1, 0.1, 0.1};
  engine::Simulation s(test::glass_table(0.9, 0.3), {}, settings);
  s.add_particle({0, 0, 0.001, {0.09, 0, 0}, {5.0, 0, 0}, {}});
  const std::string msg = run_until_error(s, 1000);
  EXPECT_NE(msg.find("particle 0 left the domain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x outside [-0.1, 0.1]"), std::string::npos) << msg;
  // In the step it crossed: 5 m/s covers 0.01 m in 200 steps.
  EXPECT_NEAR(s.particles().x[0].x, 0.1, 5.0 * 1e-5 + 1e-12);
}

TEST(RunChecks, ATunnellingBeadStopsAChuteRun) {
  geometry::ChuteSpec spec;
  spec.length = 0.4;
  spec.inclination_deg = 30.0;
  spec.section = std::make_shared<geometry::CrossSection>(geometry::CrossSection::semicircle(0.04));
  spec.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
  spec.gate = 0.15;
  const geometry::Chute chute(spec);
  // No walls in the simulation: the classification alone is under test (the wall's own
  // overlap check would stop a bead that deep in it first).
  engine::Simulation s(test::glass_table(0.9, 0.3), {}, test::settings(1e-5, {}, 2e-4));
  // Below the chute's wall: through it.
  s.add_particle({0, 0, 0.001, {0.3, 0.0, -0.01}, {0, 0, -1.0}, {}});
  chute::ExitRemoval exit(chute);
  s.step();
  try {
    exit.update(s);
    FAIL() << "no error";
  } catch (const core::SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 0 left the chute through its wall"),
              std::string::npos)
        << e.what();
  }
  // Over the rim is a bounce, counted, not an error.
  engine::Simulation s2(test::glass_table(0.9, 0.3), {}, test::settings(1e-5, {}, 2e-4));
  s2.add_particle({0, 0, 0.001, {0.3, 0.06, 0.05}, {}, {}});
  chute::ExitRemoval exit2(chute);
  s2.step();
  exit2.update(s2);
  ASSERT_EQ(exit2.escapes().size(), 1u);
  EXPECT_EQ(exit2.escapes()[0].place, geometry::Place::kOverRim);
}
