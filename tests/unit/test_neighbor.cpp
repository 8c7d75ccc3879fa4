// The Verlet list against a brute-force N^2 search, on random dense packings of mixed sizes,
// before and after many rebuilds; contact history across rebuilds and removals.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <omp.h>
#include <algorithm>
#include <array>

#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <utility>

#include "support.hpp"
#include "talus/contact/history.hpp"
#include "talus/core/archive.hpp"
#include "talus/integrate/velocity_verlet.hpp"
#include "talus/neighbor/periodic_box.hpp"
#include "talus/neighbor/verlet_list.hpp"

using namespace talus;
using core::Vec3;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet brute_force(const state::ParticleStore& p, double skin) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (core::norm2(p.x[i] - p.x[j]) < cut * cut)
        s.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  }
  return s;
}

PairSet listed(const state::ParticleStore& p, const neighbor::VerletList& l) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = l.first[i]; k < l.first[i + 1]; ++k) {
      const std::uint32_t a = p.id[i], b = p.id[l.second[k]];
      s.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return s;
}

// The particles put in the cell order of the list's own grid, as Simulation does before each
// build: the list then visits only half of the stencil.
void put_in_cell_order(state::ParticleStore& p, double skin, const neighbor::PeriodicBox& box) {
  neighbor::CellGrid g;
  g.build(p, neighbor::VerletList::cutoff(p, skin), box);
  p.permute(g.items());
}

// Pairs actually touching, by id.
PairSet touching(const state::ParticleStore& p) { return brute_force(p, 0.0); }

}  // namespace

TEST(VerletList, MatchesBruteForceOnRandomMixedPackings) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    state::ParticleStore p;
    std::uniform_real_distribution<double> pos(0.0, 0.03), rad(0.0005, 0.0025);
    for (int i = 0; i < 1500; ++i)
      p.add({0, 0, rad(rng), {pos(rng), pos(rng), pos(rng)}, {}, {}}, 2500.0);
    neighbor::VerletList l;
    const double skin = 0.0004 * trial;
    l.build(p, skin);
    const PairSet bf = brute_force(p, skin);
    EXPECT_EQ(listed(p, l), bf) << "trial " << trial;
    EXPECT_EQ(l.pair_count(), bf.size());
    neighbor::VerletList sorted;
    state::ParticleStore q = p;
    put_in_cell_order(q, skin, {});
    sorted.build(q, skin);
    EXPECT_EQ(listed(q, sorted), brute_force(q, skin)) << "trial " << trial << ", in cell order";
    // Each pair names its row.
    ASSERT_EQ(l.owner.size(), l.pair_count());
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t k = l.first[i]; k < l.first[i + 1]; ++k) EXPECT_EQ(l.owner[k], i);
  }
}

TEST(VerletList, AFarOutlierDoesNotBlowUpTheGrid) {
  state::ParticleStore p;
  p.add({0, 0, 0.001, {0, 0, 0}, {}, {}}, 2500.0);
  p.add({0, 0, 0.001, {0.0015, 0, 0}, {}, {}}, 2500.0);
  p.add({0, 0, 0.001, {1000.0, -500.0, 300.0}, {}, {}}, 2500.0);
  neighbor::VerletList l;
  l.build(p, 0.0001);
  EXPECT_EQ(listed(p, l), brute_force(p, 0.0001));
}

namespace {

// A dense, agitated mixture of 2 mm and 3 mm beads in a closed box under gravity.
engine::Simulation agitated_box(int n_side, std::uint32_t seed, std::size_t reorder_every = 0) {
  const std::vector<geometry::Wall> walls = test::closed_box(0.004 * n_side);
  engine::Settings settings = test::settings(1e-5, {0.0, 0.0, -9.81}, 3e-4);
  settings.reorder_every = reorder_every;
  engine::Simulation s(test::glass_table(0.9, 0.3), walls, settings);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-0.0002, 0.0002), vel(-0.5, 0.5);
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j)
      for (int k = 0; k < n_side; ++k) {
        const double r = ((i + j + k) % 3 == 0) ? 0.0015 : 0.001;
        s.add_particle({0,
                        0,
                        r,
                        {0.004 * (i + 0.5) + jit(rng), 0.004 * (j + 0.5) + jit(rng),
                         0.004 * (k + 0.5) + jit(rng)},
                        {vel(rng), vel(rng), vel(rng)},
                        {}});
      }
  return s;
}

}  // namespace

// The pair list is good while every particle is within half the skin of where it was at the
// build plus the common displacement (VerletList::needs_rebuild), the wall candidates (of
// plane walls, whose distance is exact) while it is within the skin of where it was when they
// were found. Most steps the tests answer from bounds on the drift (DriftBound) without
// looking at the particles: after every step of an agitated box, no particle is beyond either.
TEST(VerletList, NoParticleEverStraysBeyondHalfTheSkin) {
  engine::Simulation s = agitated_box(8, 7);
  const double half_skin = 0.5 * s.settings().skin;
  double worst = 0.0, worst_wall = 0.0;
  for (int step = 0; step < 2000; ++step) {
    s.step();
    const auto& x = s.particles().x;
    const auto& ref = s.neighbor_list().positions_at_build();
    const auto& wall_ref = s.wall_candidates().at_build;
    const Vec3 common = s.neighbor_list().common_drift();
    ASSERT_EQ(x.size(), ref.size());
    ASSERT_EQ(x.size(), wall_ref.size());
    ASSERT_EQ(s.wall_candidates().reach, (1.0 - 1e-6) * s.settings().skin);
    for (std::size_t i = 0; i < x.size(); ++i) {
      worst = std::max(worst, core::norm(x[i] - ref[i] - common));
      worst_wall = std::max(worst_wall, core::norm(x[i] - wall_ref[i]));
    }
    ASSERT_LE(worst, half_skin) << "at step " << step;
    ASSERT_LE(worst_wall, s.wall_candidates().reach) << "at step " << step;
  }
  // Not trivially: the particles came close to the limits, and the lists were rebuilt often.
  EXPECT_GT(worst, 0.8 * half_skin);
  EXPECT_GT(worst_wall, 0.9 * half_skin);
  EXPECT_GT(s.neighbor_builds(), 20u);
  EXPECT_GE(s.wall_candidates().builds, s.neighbor_builds());
}

// A lattice moving as one body keeps its pair list however far it goes (no pair distance
// changes), while its wall candidates, which measure from the walls, are found again as it
// moves; and no contact is missed.
TEST(VerletList, AFlowMovingAsOneKeepsItsList) {
  // Neighbours just touching, with no relative motion, sliding along x at 1 m/s, no gravity.
  engine::Simulation moving(test::glass_table(0.9, 0.3), {},
                            test::settings(1e-5, {0.0, 0.0, 0.0}, 3e-4));
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        moving.add_particle({0, 0, 0.001, {0.002 * i, 0.002 * j, 0.002 * k}, {1.0, 0.0, 0.0}, {}});
  moving.step();
  const std::size_t builds = moving.neighbor_builds();
  for (int step = 0; step < 2000; ++step) moving.step();  // 20 mm, 66 skins
  EXPECT_EQ(moving.neighbor_builds(), builds);
  // The candidates found again each time the lattice has moved their reach, the skin (there
  // is no wall whose distance is not exact): every 30 steps of 10 um, after the first build.
  const double reach = moving.wall_candidates().reach;
  EXPECT_EQ(reach, (1.0 - 1e-6) * 3e-4);
  EXPECT_NEAR(static_cast<double>(moving.wall_candidates().builds), 1.0 + 0.02 / reach, 1.0);
  const PairSet in_list = listed(moving.particles(), moving.neighbor_list());
  const PairSet touch = brute_force(moving.particles(), 0.0001);
  for (const auto& pr : touch) EXPECT_TRUE(in_list.count(pr)) << pr.first << "-" << pr.second;
  EXPECT_GT(touch.size(), 300u);
}

// What bounds the drift: kick_drift's largest |v - centre|^2, with no centre the largest
// |v|^2, on one thread and on several, with a NaN velocity (which must not pass for a small
// one).
TEST(KickDrift, ReturnsTheLargestSquaredSpeedItDriftedWith) {
  state::ParticleStore p;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 5001; ++k) {
    state::ParticleInit in;
    in.radius = 1e-3;
    in.velocity = {u(rng), u(rng), u(rng)};
    p.add(in, 2500.0);
    p.f.back() = Vec3{u(rng), u(rng), u(rng)} * 1e-3;
  }
  const int threads = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    state::ParticleStore q = p;
    const double got = integrate::kick_drift(q, 1e-5).figures.spread2;
    double want = 0.0;
    for (const Vec3& v : q.v) want = std::max(want, core::norm2(v));
    EXPECT_EQ(got, want) << t << " threads";
    EXPECT_GT(want, 3.0);
    q.v[2500].y = -std::numeric_limits<double>::quiet_NaN();
    q.f[2500] = {};
    EXPECT_TRUE(std::isnan(integrate::kick_drift(q, 1e-5).figures.spread2)) << t << " threads";
  }
  omp_set_num_threads(threads);
  state::ParticleStore none;
  EXPECT_EQ(integrate::kick_drift(none, 1e-5).figures.spread2, 0.0);
}

// The displacements' figures, four particles at a time and the rest one by one, on blocks of
// threads: those of a plain loop, for every count and split; and moved_beyond from them.
TEST(Displacements, AreThoseOfAPlainLoopForAnyCount) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  const Vec3 centre{2e-4, -1e-4, 3e-4};
  const int threads = omp_get_max_threads();
  for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 7u, 9u, 4096u, 4099u, 6001u}) {
    std::vector<Vec3> x(n), ref(n);
    for (std::size_t i = 0; i < n; ++i) {
      ref[i] = {u(rng), u(rng), u(rng)};
      x[i] = ref[i] + Vec3{u(rng), u(rng), u(rng)};
    }
    double most2 = 0.0, spread2 = 0.0;
    Vec3 lo, hi;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 d = x[i] - ref[i];
      most2 = std::max(most2, core::norm2(d));
      spread2 = std::max(spread2, core::norm2(d - centre));
      for (int a = 0; a < 3; ++a) {
        lo[a] = i == 0 ? d[a] : std::min(lo[a], d[a]);
        hi[a] = i == 0 ? d[a] : std::max(hi[a], d[a]);
      }
    }
    for (int t : {1, 2, 3}) {
      omp_set_num_threads(t);
      const core::Spread got = neighbor::displacements(x, ref, centre);
      EXPECT_EQ(neighbor::displacements(x, ref, {}).spread2, most2) << n << " particles, " << t;
      EXPECT_EQ(got.spread2, spread2) << n << " particles, " << t << " threads";
      EXPECT_TRUE(got.lo == lo && got.hi == hi) << n << " particles, " << t << " threads";
      EXPECT_EQ(neighbor::moved_beyond(x, ref, 1.001 * std::sqrt(most2)), false) << n;
      if (n > 0) {
        EXPECT_EQ(neighbor::moved_beyond(x, ref, 0.999 * std::sqrt(most2)), true) << n;
      }
    }
  }
  omp_set_num_threads(threads);
}

TEST(VerletList, NeverMissesAContactAcrossManyRebuilds) {
  engine::Simulation s = agitated_box(8, 7);
  std::size_t seen_contacts = 0;
  for (int step = 0; step < 3000; ++step) {
    s.step();
    if (step % 50 == 0) {
      const PairSet in_list = listed(s.particles(), s.neighbor_list());
      for (const auto& pr : touching(s.particles())) {
        EXPECT_TRUE(in_list.count(pr))
            << "pair " << pr.first << "-" << pr.second << " at step " << step;
        ++seen_contacts;
      }
    }
  }
  EXPECT_GT(s.neighbor_builds(), 20u);
  EXPECT_GT(seen_contacts, 100u);
  // Right after a rebuild the list is exactly the brute-force set.
  s.rebuild_neighbors();
  EXPECT_EQ(listed(s.particles(), s.neighbor_list()),
            brute_force(s.particles(), s.settings().skin));
}

namespace {
std::map<std::uint64_t, Vec3> history_by_key(const engine::Simulation& s) {
  // Oriented from the lower id to the higher, as stored.
  std::map<std::uint64_t, Vec3> m;
  const auto& p = s.particles();
  const auto& l = s.neighbor_list();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = l.first[i]; k < l.first[i + 1]; ++k)
      if (!(s.pair_history()[k] == Vec3{}))
        m[neighbor::pair_key(p.id[i], p.id[l.second[k]])] =
            s.pair_history()[k] * neighbor::pair_orientation(p.id[i], p.id[l.second[k]]);
  return m;
}

// Every spring of `before` between two particles left (`left(id)`) is in `after` unchanged, and
// none with a removed one; returns how many were kept.
template <class Left>
std::size_t expect_springs_kept(const std::map<std::uint64_t, Vec3>& before,
                                const std::map<std::uint64_t, Vec3>& after, Left&& left) {
  std::size_t kept = 0;
  for (const auto& [key, xi] : before) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
    if (left(a) && left(b)) {
      EXPECT_TRUE(after.count(key) && after.at(key) == xi) << "spring " << a << "-" << b;
      ++kept;
    } else {
      EXPECT_FALSE(after.count(key)) << "spring " << a << "-" << b;
    }
  }
  return kept;
}
}  // namespace

TEST(ContactHistory, SurvivesARebuildUnchanged) {
  // Settled for 0.2 s: a bed with many sticking contacts.
  engine::Simulation s = agitated_box(6, 11);
  for (int step = 0; step < 20000; ++step) s.step();
  const auto before = history_by_key(s);
  ASSERT_GT(before.size(), 50u) << "the test needs sticking contacts";
  s.rebuild_neighbors();
  EXPECT_EQ(history_by_key(s), before);
}

TEST(ContactHistory, FollowsTheParticlesWhenTheyAreReordered) {
  // Re-ordered in cell order at every rebuild: slots change, springs stay with their pairs,
  // and the list is still exactly the brute-force set.
  engine::Simulation s = agitated_box(6, 17, 1);
  for (int step = 0; step < 20000; ++step) s.step();
  const auto before = history_by_key(s);
  ASSERT_GT(before.size(), 50u) << "the test needs sticking contacts";
  // Added with x slowest, re-ordered with z slowest: the slots are no longer the ids.
  std::vector<std::uint32_t> added(s.particles().size());
  std::iota(added.begin(), added.end(), 0u);
  EXPECT_NE(s.particles().id, added);
  // Moved within its cell or to the next: a re-order at this rebuild carries the springs too.
  s.rebuild_neighbors();
  EXPECT_EQ(history_by_key(s), before);
  EXPECT_EQ(listed(s.particles(), s.neighbor_list()),
            brute_force(s.particles(), s.settings().skin));
}

TEST(ContactHistory, SurvivesRemovalOfOtherParticles) {
  engine::Simulation s = agitated_box(6, 13);
  for (int step = 0; step < 20000; ++step) s.step();
  const auto before = history_by_key(s);
  // Remove every particle with an odd id: contacts between even ids keep their springs.
  std::vector<char> flag(s.particles().size());
  for (std::size_t i = 0; i < flag.size(); ++i) flag[i] = s.particles().id[i] % 2;
  s.remove_particles(flag);
  s.rebuild_neighbors();
  EXPECT_GT(
      expect_springs_kept(before, history_by_key(s), [](std::uint32_t id) { return id % 2 == 0; }),
      5u);
}

// Removals while the lists wait for a rebuild (a particle was just added): the springs, keyed
// by id, are saved at the first removal, while the list's slots still name the particles, and
// not again at the second, when they no longer do. Those of pairs left survive the rebuild.
TEST(ContactHistory, SurvivesRemovalsBeforeAPendingRebuild) {
  engine::Simulation s = agitated_box(6, 13);
  for (int step = 0; step < 20000; ++step) s.step();
  const auto before = history_by_key(s);
  const double side = 0.004 * 6;
  s.add_particle({0, 0, 0.001, {0.5 * side, 0.5 * side, 0.9 * side}, {}, {}});
  for (std::uint32_t k : {2u, 3u}) {
    std::vector<char> flag(s.particles().size());
    for (std::size_t i = 0; i < flag.size(); ++i) flag[i] = s.particles().id[i] % k == k - 1;
    s.remove_particles(flag);
  }
  s.rebuild_neighbors();
  EXPECT_GT(expect_springs_kept(before, history_by_key(s),
                                [](std::uint32_t id) { return id % 2 == 0 && id % 3 != 2; }),
            5u);
}

// A removal keeps the lists: no rebuild, the list the one a build from the same positions
// makes of the particles left, the springs of the pairs left in place, the wall candidates
// renumbered, and no contact missed in the steps after (beads leave the paper's chute at
// thousands of steps).
TEST(ContactHistory, ARemovalKeepsTheListsWithoutARebuild) {
  engine::Simulation s = agitated_box(6, 13, 1);
  for (int step = 0; step < 20000; ++step) s.step();
  const std::size_t builds = s.neighbor_builds();
  const auto before = history_by_key(s);
  std::map<std::uint64_t, Vec3> walls_before;
  for (std::size_t e = 0; e < s.wall_candidates().size(); ++e)
    walls_before[s.wall_candidates().key[e]] = s.wall_history()[e];
  std::vector<char> flag(s.particles().size());
  for (std::size_t i = 0; i < flag.size(); ++i) flag[i] = s.particles().id[i] % 3 == 1;
  const auto& slot_after = s.remove_particles(flag);
  ASSERT_EQ(slot_after.size(), flag.size());
  EXPECT_EQ(s.neighbor_builds(), builds);
  // The list as built from the positions it was built from.
  state::ParticleStore at_build = s.particles();
  at_build.x = s.neighbor_list().positions_at_build();
  neighbor::VerletList fresh;
  fresh.build(at_build, s.settings().skin);
  const neighbor::VerletList& kept = s.neighbor_list();
  EXPECT_EQ(kept.first, fresh.first);
  EXPECT_EQ(kept.second, fresh.second);
  EXPECT_EQ(kept.owner, fresh.owner);
  EXPECT_EQ(kept.image, fresh.image);
  // The springs of the pairs left, and of the candidates left, where they were.
  EXPECT_GT(
      expect_springs_kept(before, history_by_key(s), [](std::uint32_t id) { return id % 3 != 1; }),
      5u);
  std::size_t wall_springs = 0;
  for (std::size_t e = 0; e < s.wall_candidates().size(); ++e) {
    const std::uint32_t i = s.wall_candidates().particle[e];
    ASSERT_LT(i, s.particles().size());
    EXPECT_NE(s.particles().id[i] % 3, 1u);
    const std::uint64_t key = s.wall_candidates().key[e];
    EXPECT_EQ(key & 0xffffffffu, s.particles().id[i]);
    EXPECT_EQ(s.wall_history()[e], walls_before.at(key));
    wall_springs += !(s.wall_history()[e] == Vec3{});
  }
  EXPECT_GT(wall_springs, 0u);
  // Still in wall order, which the wall loop's runs rely on.
  const auto& walls = s.wall_candidates().wall;
  EXPECT_TRUE(std::is_sorted(walls.begin(), walls.end()));
  EXPECT_NE(walls.front(), walls.back());
  // And every contact listed in the steps after.
  for (int step = 0; step < 500; ++step) {
    s.step();
    const PairSet in_list = listed(s.particles(), s.neighbor_list());
    for (const auto& pr : touching(s.particles()))
      ASSERT_TRUE(in_list.count(pr))
          << "pair " << pr.first << "-" << pr.second << " at step " << step;
  }
}

// After a removal the pair loop goes on from the near pairs and the wall loop from the
// clearances it had, renumbered: the steps after give the same bits as a copy of the
// simulation restored from a checkpoint, whose loops start afresh (every pair and every
// candidate looked at).
TEST(ContactHistory, ARemovalKeepsTheNearPairsAndClearances) {
  engine::Simulation s = agitated_box(6, 13);
  for (int step = 0; step < 20000; ++step) s.step();
  std::vector<char> flag(s.particles().size());
  for (std::size_t i = 0; i < flag.size(); ++i) flag[i] = s.particles().id[i] % 5 == 2;
  s.remove_particles(flag);
  core::ArchiveWriter out;
  s.save(out);
  engine::Simulation fresh = agitated_box(6, 14);
  core::ArchiveReader in(out.data());
  fresh.restore(in);
  const std::size_t builds = s.neighbor_builds();
  for (int step = 0; step < 300; ++step) {
    s.step();
    fresh.step();
    if (step == 20) {
      EXPECT_EQ(s.neighbor_builds(), builds);  // on the list kept through it
    }
  }
  ASSERT_EQ(s.particles().size(), fresh.particles().size());
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    ASSERT_EQ(s.particles().x[i], fresh.particles().x[i]) << i;
    ASSERT_EQ(s.particles().w[i], fresh.particles().w[i]) << i;
  }
  EXPECT_EQ(s.pair_history(), fresh.pair_history());
  EXPECT_EQ(s.wall_history(), fresh.wall_history());
}

// keep_entries moves runs of entries, found by bisection: the same as a copy entry by entry,
// whatever was dropped (nothing, everything, the ends, single entries and stretches).
TEST(NeighborList, KeepEntriesMovesWhatIsLeft) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = trial % 50;
    std::bernoulli_distribution drop(trial % 4 == 0 ? 0.5 : 0.05);
    std::vector<std::uint32_t> kept;
    for (std::uint32_t k = 0; k < n; ++k)
      if (!(trial == 1 || drop(rng))) kept.push_back(k);
    std::vector<int> a(n), want;
    std::iota(a.begin(), a.end(), 100);
    for (std::uint32_t k : kept) want.push_back(a[k]);
    neighbor::keep_entries(a, kept);
    EXPECT_EQ(a, want) << trial;
  }
}

TEST(ContactHistory, DroppedWhenTheContactOpens) {
  // Two spheres in an oblique glancing contact: the spring loads while touching and is zero
  // from the step the contact opens.
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-6);
  s.add_particle({0, 0, 0.001, {0, 0, 0}, {0.1, 0.02, 0}, {}});
  s.add_particle({0, 0, 0.001, {0.00199, 0.0, 0}, {-0.1, -0.02, 0}, {}});
  bool loaded = false;
  for (int step = 0; step < 4000; ++step) {
    s.step();
    const auto& p = s.particles();
    const bool touching_now = core::norm(p.x[1] - p.x[0]) < 0.002;
    const bool has_spring = !s.pair_history().empty() && !(s.pair_history()[0] == Vec3{});
    if (touching_now && has_spring) loaded = true;
    if (!touching_now) {
      EXPECT_FALSE(has_spring) << "step " << step;
    }
  }
  EXPECT_TRUE(loaded);
}

namespace {

// Pairs within the cut-off under the minimum image of a periodic box.
PairSet brute_force_periodic(const state::ParticleStore& p, double skin,
                             const neighbor::PeriodicBox& box) {
  PairSet s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[j] - p.x[i];
      for (int a = 0; a < 3; ++a) {
        if (box.periodic[a]) d[a] -= box.length(a) * std::round(d[a] / box.length(a));
      }
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (core::norm2(d) < cut * cut)
        s.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  }
  return s;
}

}  // namespace

TEST(VerletList, PeriodicBoxMatchesMinimumImageBruteForce) {
  std::mt19937 rng(8);
  neighbor::PeriodicBox box;
  box.periodic = {true, true, false};
  box.lo = {0.0, 0.0, 0.0};
  box.hi = {0.02, 0.03, 0.02};
  for (int trial = 0; trial < 3; ++trial) {
    state::ParticleStore p;
    std::uniform_real_distribution<double> ux(0.0, 0.02), uy(0.0, 0.03), rad(0.0005, 0.0015);
    for (int i = 0; i < 1200; ++i)
      p.add({0, 0, rad(rng), {ux(rng), uy(rng), ux(rng)}, {}, {}}, 2500.0);
    neighbor::VerletList l;
    l.build(p, 0.0003 * trial, box);
    const PairSet bf = brute_force_periodic(p, 0.0003 * trial, box);
    EXPECT_EQ(listed(p, l), bf) << "trial " << trial;
    EXPECT_EQ(l.pair_count(), bf.size()) << "each pair once";
    std::size_t across = 0;
    for (auto code : l.image) across += code != neighbor::kNoShift;
    EXPECT_GT(across, 50u) << "pairs across the periodic boundaries";
    put_in_cell_order(p, 0.0003 * trial, box);
    l.build(p, 0.0003 * trial, box);
    EXPECT_EQ(listed(p, l), brute_force_periodic(p, 0.0003 * trial, box))
        << "trial " << trial << ", in cell order";
  }
}

// A split run's list (Simulation::build_pair_list): rows for its own particles, the first ones,
// and its ghosts after them as partners only. Own particles in the cell order of their own grid
// (as the run re-orders them before it makes the ghosts), ghosts on both sides of the slab and
// one far away (a parked ghost): the list holds each pair with an own particle once, and the
// ghosts' rows are empty; in cell order (half the stencil for the own, all of it for the
// ghosts) and not.
TEST(VerletList, RowsForTheFirstParticlesWithTheOthersAsPartners) {
  std::mt19937 rng(26);
  neighbor::PeriodicBox box;
  box.periodic = {false, true, false};
  box.lo = {0.0, 0.0, 0.0};
  box.hi = {0.1, 0.02, 0.02};
  const double skin = 0.0004;
  for (int trial = 0; trial < 3; ++trial) {
    state::ParticleStore p;
    std::uniform_real_distribution<double> own_x(0.01, 0.03), left(0.004, 0.01), right(0.03, 0.036),
        uy(0.0, 0.02), rad(0.0005, 0.0015);
    for (int i = 0; i < 1500; ++i)
      p.add({0, 0, rad(rng), {own_x(rng), uy(rng), uy(rng)}, {}, {}}, 2500.0);
    // The largest size among the own, so that the list's cells are those of their order.
    p.add({0, 0, 0.0015, {0.02, 0.01, 0.01}, {}, {}}, 2500.0);
    if (trial > 0) put_in_cell_order(p, skin, box);
    const std::size_t own = p.size();
    for (int i = 0; i < 400; ++i) {
      const double x = i % 2 ? left(rng) : right(rng);
      p.add({0, 0, rad(rng), {x, uy(rng), uy(rng)}, {}, {}}, 2500.0);
    }
    p.add({0, 0, 0.001, {1e5, 0.01, 0.01}, {}, {}}, 2500.0);
    neighbor::VerletList l;
    l.build(p, skin, box, own);
    PairSet want;
    for (const auto& pr : brute_force_periodic(p, skin, box))
      if (std::min(pr.first, pr.second) < own) want.insert(pr);
    EXPECT_EQ(listed(p, l), want) << "trial " << trial;
    EXPECT_EQ(l.pair_count(), want.size()) << "each pair once";
    for (std::size_t i = own; i < p.size(); ++i) EXPECT_EQ(l.first[i], l.first[i + 1]) << i;
    EXPECT_GT(want.size(), 1000u);
  }
}

// The grid numbers its cells with the axis of most cells slowest, whichever that is and
// whichever axes are periodic: the list is the brute force's for a box long along each axis
// in turn, under each set of periodic axes, in cell order (half the stencil) and not.
TEST(VerletList, MatchesBruteForceWhicheverAxisIsLongest) {
  std::mt19937 rng(9);
  const std::array<std::array<bool, 3>, 5> periods = {{{true, true, false},
                                                       {true, false, true},
                                                       {false, true, true},
                                                       {true, true, true},
                                                       {false, false, false}}};
  const double skin = 0.0003;
  for (int longest = 0; longest < 3; ++longest) {
    for (const auto& periodic : periods) {
      neighbor::PeriodicBox box;
      box.periodic = periodic;
      for (int a = 0; a < 3; ++a) box.hi[a] = a == longest ? 0.036 : 0.016;
      state::ParticleStore p;
      std::uniform_real_distribution<double> u(0.0, 1.0), rad(0.0005, 0.0015);
      for (int i = 0; i < 900; ++i)
        p.add({0, 0, rad(rng), {u(rng) * box.hi.x, u(rng) * box.hi.y, u(rng) * box.hi.z}, {}, {}},
              2500.0);
      neighbor::CellGrid grid;
      grid.build(p, neighbor::VerletList::cutoff(p, skin), box);
      EXPECT_EQ(grid.axis(2), longest);
      const PairSet bf = brute_force_periodic(p, skin, box);
      neighbor::VerletList l;
      put_in_cell_order(p, skin, box);
      l.build(p, skin, box);
      const std::string what =
          fmt::format("longest along {}, periodic {}{}{}", "xyz"[longest], periodic[0] ? "x" : "",
                      periodic[1] ? "y" : "", periodic[2] ? "z" : "");
      EXPECT_EQ(listed(p, l), bf) << what;
      EXPECT_EQ(l.pair_count(), bf.size()) << what;
    }
  }
}

TEST(PeriodicBox, AGasConservesMomentumAcrossTheBoundaries) {
  engine::Settings st = test::settings(1e-5, {}, 3e-4);
  st.box.periodic = {true, true, true};
  st.box.lo = {0.0, 0.0, 0.0};
  st.box.hi = {0.02, 0.02, 0.02};
  engine::Simulation s(test::glass_table(1.0, 0.3), {}, st);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> vel(-0.5, 0.5);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
        s.add_particle({0,
                        0,
                        (i + j + k) % 2 ? 0.0009 : 0.0012,
                        {0.0025 * i + 0.00125, 0.0025 * j + 0.00125, 0.0025 * k + 0.00125},
                        {vel(rng), vel(rng), vel(rng)},
                        {}});
  auto momentum = [&] {
    Vec3 m;
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      m += s.velocity(i) * s.particles().mass[i];
    return m;
  };
  const Vec3 p0 = momentum();
  double scale = 0.0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    scale += s.particles().mass[i] * core::norm(s.velocity(i));
  for (int n = 0; n < 20000; ++n) s.step();
  const Vec3 p1 = momentum();
  EXPECT_LT(core::norm(p1 - p0), 1e-12 * scale);
  // Every bead is still inside the box after the last rebuild's wrap (to a skin's drift).
  for (const Vec3& x : s.particles().x)
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(x[a], -3e-4);
      EXPECT_LT(x[a], 0.02 + 3e-4);
    }
  EXPECT_GT(s.contact_count() + s.neighbor_builds(), 100u);
}

TEST(VerletList, BuiltTheSameOnAnyThreadCount) {
  // Above the one-thread threshold the rows are found in blocks, one per thread, and joined.
  std::mt19937 rng(77);
  state::ParticleStore p;
  std::uniform_real_distribution<double> pos(0.0, 0.05), rad(0.0005, 0.0015);
  for (std::size_t i = 0; i < neighbor::kParallelBuildMin + 3001; ++i)
    p.add({0, 0, rad(rng), {pos(rng), pos(rng), pos(rng)}, {}, {}}, 2500.0);
  std::vector<neighbor::VerletList> lists(3);
  for (int t = 1; t <= 3; ++t) {
    omp_set_num_threads(t);
    lists[t - 1].build(p, 0.0005);
  }
  omp_set_num_threads(1);
  EXPECT_EQ(listed(p, lists[0]), brute_force(p, 0.0005));
  for (int t = 1; t < 3; ++t) {
    EXPECT_EQ(lists[t].first, lists[0].first) << t + 1 << " threads";
    EXPECT_EQ(lists[t].second, lists[0].second) << t + 1 << " threads";
    EXPECT_EQ(lists[t].image, lists[0].image) << t + 1 << " threads";
    EXPECT_EQ(lists[t].owner, lists[0].owner) << t + 1 << " threads";
  }
}
