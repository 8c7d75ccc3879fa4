// Energy conservation: with e = 1 and no friction, a dense gas of mixed beads in a closed
// box conserves its energy; the bound is a drift below 0.1 % over 10^5 steps.
// The conserved quantity is kinetic plus Hertz elastic energy. Kinetic energy alone is not
// conserved at any instant in a dense gas of these soft beads (Y = 5 MPa): 5 to 9 % of it is
// stored in the contacts compressed at that moment, so the test checks the total at every
// sample, and checks that the gas really is dense (a large share stored in contacts).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support.hpp"
#include "talus/contact/hertz_mindlin.hpp"
#include "talus/contact/mixing.hpp"

using namespace talus;
using core::Vec3;

namespace {

double kinetic(const engine::Simulation& s) {
  const auto& p = s.particles();
  double k = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    k += 0.5 * p.mass[i] * core::norm2(s.velocity(i)) +
         0.5 / p.inv_inertia[i] * core::norm2(s.angular_velocity(i));
  return k;
}

double elastic(const engine::Simulation& s) {
  const auto& p = s.particles();
  const double y = s.pair_table().params<contact::HertzMindlin>(0, 0).youngs_eff;
  double u = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double d = p.radius[i] + p.radius[j] - core::norm(p.x[j] - p.x[i]);
      if (d > 0.0) u += contact::hertz_energy(y, contact::harmonic(p.radius[i], p.radius[j]), d);
    }
    for (const auto& w : s.walls()) {
      const double d = p.radius[i] - geometry::nearest(w.shape, p.x[i]).distance;
      if (d > 0.0) u += contact::hertz_energy(y, p.radius[i], d);
    }
  }
  return u;
}

}  // namespace

TEST(Energy, ElasticFrictionlessDenseGasConservesEnergy) {
  const double L = 0.02;
  const std::vector<geometry::Wall> walls = test::closed_box(L);
  auto s = test::make_sim(test::glass_table(1.0, 0.0), walls, 1e-5, {}, 3e-4);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> vel(-0.5, 0.5);
  // 512 beads on a lattice of 2.5 mm (solid fraction about 0.24): many collisions per bead.
  const int n = 8;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double r = (i + j + k) % 2 ? 0.0009 : 0.0012;
        s.add_particle({0,
                        0,
                        r,
                        {L * (i + 0.5) / n, L * (j + 0.5) / n, L * (k + 0.5) / n},
                        {vel(rng), vel(rng), vel(rng)},
                        {}});
      }
  const double k0 = kinetic(s);
  ASSERT_EQ(elastic(s), 0.0);

  double worst_total = 0.0, most_stored = 0.0;
  for (int step = 1; step <= 100000; ++step) {
    s.step();
    if (step % 1000 == 0) {
      const double u = elastic(s);
      const double total = kinetic(s) + u;
      worst_total = std::max(worst_total, std::fabs(total - k0) / k0);
      most_stored = std::max(most_stored, u / k0);
    }
  }
  EXPECT_LT(worst_total, 1e-3);
  EXPECT_GT(most_stored, 0.03) << "not a dense gas: contacts hold little energy";
  EXPECT_GT(s.neighbor_builds(), 10u);
}
