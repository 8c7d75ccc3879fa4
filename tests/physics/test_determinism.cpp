// The same state and steps give bit-identical results on 1 and 2 threads: per-pair forces
// are summed per particle in the neighbour list's fixed order, never in thread order.

#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "support.hpp"

using namespace talus;

namespace {

state::ParticleStore run(int threads, std::size_t& contacts) {
  omp_set_num_threads(threads);
  std::vector<geometry::Wall> walls{test::floor_wall()};
  auto s = test::make_sim(test::glass_table(0.9, 0.3, 0.01), walls, 1e-5, {1.0, 0.0, -9.81}, 3e-4);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> jit(-2e-4, 2e-4);
  // 2000 beads (above the one-thread threshold of the force loops) in a loose block.
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        s.add_particle(
            {0,
             0,
             (i + j + k) % 3 ? 0.001 : 0.0015,
             {0.0035 * i + jit(rng), 0.0035 * j + jit(rng), 0.002 + 0.0035 * k + jit(rng)},
             {},
             {}});
  // 0.1 s: the block lands on the floor and slides along x, with many lasting contacts.
  for (int n = 0; n < 10000; ++n) s.step();
  contacts = s.contact_count();
  omp_set_num_threads(1);
  return s.particles();
}

}  // namespace

TEST(Determinism, OneAndTwoThreadsAgreeBitForBit) {
  std::size_t ca = 0, cb = 0;
  const auto a = run(1, ca), b = run(2, cb);
  EXPECT_GT(ca, 300u);
  EXPECT_EQ(ca, cb);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.v[i], b.v[i]) << i;
    ASSERT_EQ(a.w[i], b.w[i]) << i;
  }
}
