// Runs split over ranks (engine/domain.hpp) against the same runs on one process. ctest runs
// this program under mpirun --oversubscribe -np 2 and -np 3; every rank runs every test, the
// one-process runs included, and rank 0 compares what the ranks gathered to it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "support.hpp"
#include "talus/core/comm.hpp"
#include "talus/neighbor/contact_key.hpp"
#include "talus/output/wall_load_writer.hpp"

using namespace talus;

namespace {

core::Comm* world = nullptr;

// One particle of a rank's own, as rank 0 gathers it.
struct Own {
  std::uint32_t id;
  int rank;
  core::Vec3 x, v, x_at_build;
  double radius;
};

// Every rank's own particles, by id, at rank 0 (empty elsewhere).
std::vector<Own> gather_own(const engine::Simulation& sim) {
  core::Bytes mine;
  const auto& p = sim.particles();
  const auto& at_build = sim.neighbor_list().positions_at_build();
  for (std::size_t i = 0; i < sim.owned_count(); ++i) {
    const Own o{p.id[i], world->rank(), p.x[i], sim.velocity(i), at_build[i], p.radius[i]};
    core::append_bytes(mine, o);
  }
  std::vector<Own> all;
  for (const core::Bytes& b : world->gather(mine, 0)) {
    core::ByteReader r(b);
    while (!r.at_end()) all.push_back(r.get<Own>());
  }
  std::sort(all.begin(), all.end(), [](const Own& a, const Own& b) { return a.id < b.id; });
  return all;
}

// The keys of a list's pairs with at least one of the rank's own particles, of every rank, at
// rank 0.
std::set<std::uint64_t> gather_pair_keys(const engine::Simulation& sim) {
  core::Bytes mine;
  const auto& l = sim.neighbor_list();
  const auto& id = sim.particles().id;
  for (std::size_t k = 0; k < l.pair_count(); ++k) {
    if (l.owner[k] >= sim.owned_count() && l.second[k] >= sim.owned_count()) continue;
    core::append_bytes(mine, neighbor::pair_key(id[l.owner[k]], id[l.second[k]]));
  }
  std::set<std::uint64_t> keys;
  for (const core::Bytes& b : world->gather(mine, 0)) {
    core::ByteReader r(b);
    while (!r.at_end()) keys.insert(r.get<std::uint64_t>());
  }
  return keys;
}

// The springs of a simulation by key, lower id to higher, with those of walls keyed apart:
// from the rank that owns the lower id of a pair, or the particle of a wall contact.
std::map<std::uint64_t, core::Vec3> gather_springs(const engine::Simulation& sim) {
  struct Entry {
    std::uint64_t key;
    std::uint8_t wall;
    core::Vec3 xi;
  };
  core::Bytes mine;
  const auto& l = sim.neighbor_list();
  const auto& id = sim.particles().id;
  const std::size_t own = sim.owned_count();
  for (std::size_t k = 0; k < l.pair_count(); ++k) {
    const std::uint32_t a = id[l.owner[k]], b = id[l.second[k]];
    const std::uint32_t lower_slot = a < b ? l.owner[k] : l.second[k];
    if (lower_slot >= own || sim.pair_history()[k] == core::Vec3{}) continue;
    core::append_bytes(mine, Entry{neighbor::pair_key(a, b), 0,
                                   sim.pair_history()[k] * neighbor::pair_orientation(a, b)});
  }
  const auto& c = sim.wall_candidates();
  for (std::size_t e = 0; e < c.size(); ++e) {
    if (c.particle[e] >= own || sim.wall_history()[e] == core::Vec3{}) continue;
    core::append_bytes(mine, Entry{c.key[e], 1, sim.wall_history()[e]});
  }
  std::map<std::uint64_t, core::Vec3> springs;
  const bool split = world->size() > 1 && sim.domain() != nullptr;
  const std::vector<core::Bytes> all =
      split ? world->gather(mine, 0) : std::vector<core::Bytes>{mine};
  for (const core::Bytes& b : all) {
    core::ByteReader r(b);
    while (!r.at_end()) {
      const auto e = r.get<Entry>();
      // Wall keys and pair keys are told apart by the top bit (the tests' surfaces are few).
      springs[e.key ^ (e.wall ? (1ull << 63) : 0)] = e.xi;
    }
  }
  return springs;
}

// A loose block of beads of two sizes above a floor, in a box periodic along x, sliding
// along it under gravity tilted 6 degrees; the block fills the box's length, so every cut
// runs through it.
// `nudge` moves the first bead along x: a run that differs from another by rounding alone.
engine::Simulation sliding_block(bool periodic, double nudge = 0.0) {
  engine::Settings s = test::settings(1e-5, {1.0, 0.0, -9.76}, 3e-4);
  if (periodic) {
    s.box.periodic = {true, false, false};
    s.box.lo = {0.0, 0.0, 0.0};
    s.box.hi = {0.07, 0.0, 0.0};
  }
  engine::Simulation sim(test::glass_table(0.9, 0.3), {test::floor_wall()}, s);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> jit(-2e-4, 2e-4);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        sim.add_particle({0,
                          0,
                          (i + j + k) % 3 ? 0.001 : 0.0015,
                          {0.0017 + 0.0035 * i + jit(rng) + (i + j + k == 0 ? nudge : 0.0),
                           0.0035 * j + jit(rng), 0.002 + 0.0035 * k + jit(rng)},
                          {0.05, 0.0, 0.0},
                          {}});
  return sim;
}

TEST(Split, TheListsOfTheRanksHoldTheSerialListsPairs) {
  // At the start, and after beads have crossed the cuts, been re-balanced over and wrapped
  // round the box: the pairs the ranks list about their own particles are the pairs a list
  // of one process finds from the same positions.
  engine::Simulation sim = sliding_block(true);
  sim.split_over(*world);
  ASSERT_NE(sim.domain(), nullptr);
  for (int n = 0; n < 10000; ++n) sim.step();  // the block lands and slides
  int moved_rank = 0;
  std::vector<Own> start;
  for (int stage = 0; stage < 3; ++stage) {
    const std::vector<Own> own = gather_own(sim);
    const std::set<std::uint64_t> split_keys = gather_pair_keys(sim);
    if (world->rank() != 0) {
      for (int n = 0; n < 3000; ++n) sim.step();
      continue;
    }
    // (No ASSERT while the other ranks wait at the next gather: EXPECT, and go on.)
    EXPECT_EQ(own.size(), 2000u) << "every particle on exactly one rank";
    for (std::size_t q = 0; q < own.size(); ++q) EXPECT_EQ(own[q].id, q);
    if (stage == 0) start = own;
    for (std::size_t q = 0; q < std::min(own.size(), start.size()); ++q)
      moved_rank += own[q].rank != start[q].rank;
    // One process's list, built from the positions the ranks' lists were built from.
    state::ParticleStore one;
    for (const Own& o : own) one.add({0, 0, o.radius, o.x_at_build, {}, {}}, 2500.0);
    neighbor::VerletList list;
    list.build(one, sim.settings().skin, sim.settings().box);
    std::set<std::uint64_t> serial_keys;
    for (std::size_t k = 0; k < list.pair_count(); ++k)
      serial_keys.insert(neighbor::pair_key(one.id[list.owner[k]], one.id[list.second[k]]));
    EXPECT_GT(serial_keys.size(), 3000u);
    EXPECT_EQ(split_keys, serial_keys) << "stage " << stage;
    for (int n = 0; n < 3000; ++n) sim.step();
  }
  if (world->rank() == 0) {
    EXPECT_GT(moved_rank, 100) << "beads changed rank";
    EXPECT_GT(sim.neighbor_builds(), 5u);
  }
}

TEST(Split, BeadsThatChangeRankKeepTheirContactHistory) {
  // Two columns of three beads slide along x on a rough floor, across the cuts and round the
  // periodic box, the bottom beads rolling and their springs loaded: on any rank count the
  // springs and the motion are those of one process, to rounding.
  auto column_sim = [] {
    engine::Settings s = test::settings(1e-5, {0.0, 0.0, -9.81}, 3e-4);
    s.box.periodic = {true, false, false};
    s.box.lo = {0.0, 0.0, 0.0};
    s.box.hi = {0.06, 0.0, 0.0};
    engine::Simulation sim(test::glass_table(0.5, 0.3), {test::floor_wall()}, s);
    for (double x0 : {0.008, 0.038}) {
      for (int k = 0; k < 3; ++k)
        sim.add_particle(
            {0, 0, 0.001, {x0 + 1e-4 * k, 0.0, 0.001 + 0.0019995 * k}, {0.4, 0.0, 0.0}, {}});
    }
    return sim;
  };
  engine::Simulation one = column_sim(), split = column_sim();
  split.split_over(*world);
  std::vector<int> owner_at_start;
  {
    split.prepare();
    for (const Own& o : gather_own(split)) owner_at_start.push_back(o.rank);
  }
  int changes = 0;
  for (int n = 0; n < 12000; ++n) {
    one.step();
    split.step();
    if (n % 1000 != 999) continue;
    const std::vector<Own> own = gather_own(split);
    const auto springs = gather_springs(split);
    const auto serial_springs = gather_springs(one);
    if (world->rank() != 0) continue;
    if (own.size() != 6u) {
      ADD_FAILURE() << own.size() << " beads on the ranks at step " << n + 1;
      continue;
    }
    for (std::size_t q = 0; q < own.size(); ++q) {
      changes += own[q].rank != owner_at_start[q];
      owner_at_start[q] = own[q].rank;
      // Positions compared within the box, the split run's own being wrapped at its rebuilds.
      core::Vec3 d = own[q].x - one.particles().x[q];
      d.x -= 0.06 * std::round(d.x / 0.06);
      EXPECT_LT(core::norm(d), 1e-9) << "bead " << q << " at step " << n + 1;
      EXPECT_LT(core::norm(own[q].v - one.velocity(q)), 1e-7) << "bead " << q;
    }
    EXPECT_EQ(springs.size(), serial_springs.size()) << "step " << n + 1;
    for (const auto& [key, xi] : serial_springs) {
      const auto it = springs.find(key);
      if (it == springs.end()) {
        ADD_FAILURE() << "a spring lost at step " << n + 1;
        continue;
      }
      EXPECT_LT(core::norm(it->second - xi), 1e-6 * core::norm(xi) + 1e-15) << "step " << n + 1;
    }
  }
  if (world->rank() == 0) {
    EXPECT_GE(changes, 4) << "beads changed rank, with their springs";
  }
}

TEST(Split, TheBlockFlowsAsOnOneProcess) {
  // The block of the first test for 0.08 s on one process, on one process again with one bead
  // moved by 10^-12 m, and split: the split run is as far from the first as rounding alone
  // takes a run (the runs differ in the order each bead's contact forces are summed in), on
  // the mean velocity and the mean height.
  engine::Simulation one = sliding_block(true), nudged = sliding_block(true, 1e-12),
                     split = sliding_block(true);
  split.split_over(*world);
  // The floor's load (output::wall_loads, summed over the ranks of the split run), averaged
  // over the last 2,000 steps.
  double load_one = 0.0, load_nudged = 0.0, load_split = 0.0;
  for (int n = 1; n <= 8000; ++n) {
    one.step();
    nudged.step();
    split.step();
    if (n <= 6000) continue;
    load_one += output::wall_loads(one)[0].force.z / 2000.0;
    load_nudged += output::wall_loads(nudged)[0].force.z / 2000.0;
    load_split += output::wall_loads(split)[0].force.z / 2000.0;
  }
  const std::vector<Own> own = gather_own(split);
  if (world->rank() != 0) return;
  ASSERT_EQ(own.size(), one.particles().size());
  // A split run whose loads were not summed over its ranks would carry 1/N of one process's.
  EXPECT_LT(load_one, 0.0) << "the floor is pushed down";
  EXPECT_LT(std::abs(load_split - load_one),
            10.0 * std::max(std::abs(load_nudged - load_one), 1e-5 * std::abs(load_one)))
      << load_split << " against " << load_one << " (nudged " << load_nudged << ")";
  std::printf("floor load: one process %.9g, nudged %.9g, split %.9g N\n", load_one, load_nudged,
              load_split);
  auto means = [](auto&& vx, auto&& z, std::size_t n) {
    double a = 0.0, b = 0.0;
    for (std::size_t q = 0; q < n; ++q) {
      a += vx(q);
      b += z(q);
    }
    return std::pair{a / n, b / n};
  };
  const std::size_t n = own.size();
  const auto [vx_one, z_one] = means([&](std::size_t q) { return one.velocity(q).x; },
                                     [&](std::size_t q) { return one.particles().x[q].z; }, n);
  const auto [vx_nudged, z_nudged] =
      means([&](std::size_t q) { return nudged.velocity(q).x; },
            [&](std::size_t q) { return nudged.particles().x[q].z; }, n);
  const auto [vx_split, z_split] = means([&](std::size_t q) { return own[q].v.x; },
                                         [&](std::size_t q) { return own[q].x.z; }, n);
  EXPECT_GT(vx_one, 0.05) << "the block slides";
  const double rounding_vx = std::max(std::abs(vx_nudged - vx_one), 1e-5 * vx_one);
  const double rounding_z = std::max(std::abs(z_nudged - z_one), 1e-5 * z_one);
  EXPECT_LT(std::abs(vx_split - vx_one), 10.0 * rounding_vx)
      << vx_split << " against " << vx_one << " (nudged " << vx_nudged << ")";
  EXPECT_LT(std::abs(z_split - z_one), 10.0 * rounding_z)
      << z_split << " against " << z_one << " (nudged " << z_nudged << ")";
  std::printf("mean vx: one process %.9g, nudged %.9g, %d ranks %.9g; mean z %.9g %.9g %.9g\n",
              vx_one, vx_nudged, world->size(), vx_split, z_one, z_nudged, z_split);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const std::unique_ptr<core::Comm> comm = core::mpi_world();
  world = comm.get();
  // Rank 0 reports; the others' failures come back in the exit status.
  if (world->rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  double failed = RUN_ALL_TESTS() != 0 ? 1.0 : 0.0;
  world->max({&failed, 1});
  return failed > 0.0 ? 1 : 0;
}
