// The pair loop against the contact law applied to one contact at a time: the loop gathers
// contacts into lanes and applies the law to many at once in vector registers (on a CPU that
// has them), and must still give every contact the bits the scalar law gives it.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <limits>
#include <random>
#include <string>
#include <vector>

#include "support.hpp"
#include "talus/contact/force_loops.hpp"
#include "talus/contact/hertz_mindlin.hpp"
#include "talus/contact/history.hpp"
#include "talus/contact/mixing.hpp"
#include "talus/geometry/wall_shapes.hpp"
#include "talus/neighbor/wall_candidates.hpp"

using namespace talus;
using core::Vec3;

namespace {

struct Expected {
  std::vector<Vec3> f, t, xi;
  int sliding = 0, sticking = 0, rolling = 0;
};

// Forces, torques and springs as one contact at a time through model M's force(), added in
// the list's order (the order the pair loop promises).
template <class M>
Expected one_at_a_time(const state::ParticleStore& p, const neighbor::VerletList& list,
                       const contact::PairTable& table, std::vector<Vec3> xi, double dt,
                       Vec3 gravity) {
  Expected e{std::vector<Vec3>(p.size()), std::vector<Vec3>(p.size()), {}};
  for (std::size_t i = 0; i < p.size(); ++i) e.f[i] = gravity * p.mass[i];
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const std::uint32_t i = list.owner[k], j = list.second[k];
    const Vec3 d = p.x[j] - p.x[i];
    const double ri = p.radius[i], rj = p.radius[j];
    const double dist = core::norm(d);
    if (dist >= ri + rj) {
      xi[k] = {};
      continue;
    }
    contact::Kinematics kin;
    kin.overlap = ri + rj - dist;
    kin.normal = d / dist;
    kin.v_rel = p.v[i] - p.v[j];
    kin.w_lever = p.w[i] * ri + p.w[j] * rj;
    kin.w_rel = p.w[i] - p.w[j];
    kin.r_eff = contact::harmonic(ri, rj);
    kin.m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
    const typename M::Params& c = table.params<M>(p.material[i], p.material[j]);
    const Vec3 before = xi[k] + (kin.v_rel + core::cross(kin.w_lever, kin.normal)) * dt;
    const contact::ContactForce f = M::force(c, kin, dt, xi[k]);
    // Sliding shortens the spring to the Coulomb limit; sticking keeps its projected length.
    const Vec3 kept = before - kin.normal * core::dot(before, kin.normal);
    (core::norm2(xi[k]) < 0.999 * core::norm2(kept) ? e.sliding : e.sticking) += 1;
    e.rolling += core::norm2(f.rolling_torque) > 0.0;
    e.f[i] += f.force;
    e.t[i] += f.n_cross_ft * ri + f.rolling_torque;
    e.f[j] -= f.force;
    e.t[j] += f.n_cross_ft * rj - f.rolling_torque;
  }
  e.xi = std::move(xi);
  return e;
}

}  // namespace

// A loose random heap of mixed sizes, some beads fixed, random springs (some beyond the
// Coulomb limit): the pair loop on 1, 2 and 3 threads against the law one contact at a time.
template <class M>
static void expect_the_bits_of_the_law_alone(const contact::PairTable& table) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  state::ParticleStore p;
  const int materials = static_cast<int>(table.materials().size());
  for (int n = 0; n < 3000; ++n) {
    state::ParticleInit in;
    in.material = static_cast<std::uint16_t>(n % 3 == 0 ? materials - 1 : 0);
    in.radius = 1e-3 * (1.25 + 0.25 * u(rng));
    in.position = Vec3{u(rng), u(rng), u(rng)} * 0.018;
    in.velocity = Vec3{u(rng), u(rng), u(rng)} * 0.5;
    in.angular_velocity = Vec3{u(rng), u(rng), u(rng)} * 200.0;
    in.fixed = n % 17 == 0;
    p.add(in, table.materials()[in.material].density);
  }
  neighbor::VerletList list;
  list.build(p, 1e-3);
  std::vector<Vec3> xi(list.pair_count());
  for (Vec3& s : xi) s = Vec3{u(rng), u(rng), u(rng)} * (u(rng) > 0.0 ? 1e-4 : 1e-7);
  const double dt = 1e-5;
  const Vec3 gravity{4.905, 0.0, -8.495709};
  const Expected want = one_at_a_time<M>(p, list, table, xi, dt, gravity);

  EXPECT_GT(want.sliding, 100);
  EXPECT_GT(want.sticking, 100);
  EXPECT_GT(want.rolling, 100);
  // On one thread and shared among several (each thread then takes a block of particles),
  // with the blocks the loop chooses at first (equal shares of the pairs) and with blocks as
  // uneven as a thread's measured speed could make them, some empty.
  const int threads = omp_get_max_threads();
  const std::size_t n = p.size();
  const std::vector<std::vector<std::size_t>> splits = {{},        {0, 0, n},    {0, n, n},
                                                        {0, 1, n}, {0, 7, 8, n}, {0, 0, n - 1, n}};
  for (int t : {1, 2, 3}) {
    omp_set_num_threads(t);
    for (const std::vector<std::size_t>& split : splits) {
      if (!split.empty() && split.size() != static_cast<std::size_t>(t) + 1) continue;
      // Whatever the arrays held is overwritten.
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t i = 0; i < n; ++i) p.f[i] = p.t[i] = {nan, nan, nan};
      std::vector<Vec3> springs = xi;
      contact::PairBuffer buf;
      buf.next_start = split;
      const contact::ContactStats stats =
          contact::pair_forces(p, list, table, springs, buf, dt, gravity);
      ASSERT_GT(stats.contacts, 1000u);  // many runs of lanes, and a part-filled last one
      const std::string on = fmt::format("{} threads, blocks from {}", t, fmt::join(split, " "));
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(p.f[i], want.f[i]) << on << ", force on slot " << i;
        ASSERT_EQ(p.t[i], want.t[i]) << on << ", torque on slot " << i;
      }
      for (std::size_t k = 0; k < xi.size(); ++k)
        ASSERT_EQ(springs[k], want.xi[k]) << on << ", spring " << k;
    }
  }
  omp_set_num_threads(threads);
}

TEST(PairForces, EveryContactGetsTheBitsOfTheLawAlone) {
  // Two materials with unlike coefficients, one pair with rolling friction.
  contact::PairTable two({{"glass", 2500.0, 5e6, 0.45}, {"steel", 7800.0, 2e7, 0.3}});
  test::set_hertz(two, 0, 0, 0.9, 0.3, 0.0);
  test::set_hertz(two, 0, 1, 0.6, 0.5, 0.02);
  test::set_hertz(two, 1, 1, 0.8, 0.2, 0.1);
  expect_the_bits_of_the_law_alone<contact::HertzMindlin>(two);
  // One material: the loop takes its coefficients once, not per contact.
  contact::PairTable one({{"glass", 2500.0, 5e6, 0.45}});
  test::set_hertz(one, 0, 0, 0.7, 0.4, 0.05);
  expect_the_bits_of_the_law_alone<contact::HertzMindlin>(one);
}

TEST(PairForces, HookeContactsGetTheBitsOfTheLawAlone) {
  // The same for the linear spring-dashpot: the loops compiled for another model.
  contact::PairTable two({{"glass", 2500.0, 5e6, 0.45}, {"steel", 7800.0, 2e7, 0.3}});
  test::set_hooke(two, 0, 0, 800.0, 0.9, 0.3, 0.0);
  test::set_hooke(two, 0, 1, 1500.0, 0.6, 0.5, 0.02, 300.0);
  test::set_hooke(two, 1, 1, 2500.0, 0.8, 0.2, 0.1);
  expect_the_bits_of_the_law_alone<contact::Hooke>(two);
  contact::PairTable one({{"glass", 2500.0, 5e6, 0.45}});
  test::set_hooke(one, 0, 0, 1000.0, 0.7, 0.4, 0.05);
  expect_the_bits_of_the_law_alone<contact::Hooke>(one);
}

TEST(PairTable, RefusesASecondModel) {
  contact::PairTable two({{"glass", 2500.0, 5e6, 0.45}, {"steel", 7800.0, 2e7, 0.3}});
  test::set_hertz(two, 0, 0, 0.9, 0.3);
  EXPECT_THROW(test::set_hooke(two, 0, 1, 1000.0, 0.9, 0.3), std::invalid_argument);
  EXPECT_EQ(two.model(), 0u);
}

TEST(WallForces, SkippingSpheresClearOfAWallChangesNothing) {
  // Spheres jostling near a floor and a half pipe, within the skin, touching and parting:
  // the loop that skips a sphere while it has moved less than its clearance must give the
  // same forces and springs, step by step, as one that looks at every candidate every time.
  contact::PairTable table({{"glass", 2500.0, 5e6, 0.45}});
  test::set_hertz(table, 0, 0, 0.9, 0.3, 0.05);
  std::vector<geometry::Wall> walls(2);
  walls[0].shape = geometry::Plane{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
  walls[1].shape =
      geometry::Cylinder{{-0.05, 0.0, 0.02}, {1.0, 0.0, 0.0}, 0.1, 0.02, true, {0.0, 0.0, 1.0}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  state::ParticleStore p;
  for (int n = 0; n < 400; ++n) {
    state::ParticleInit in;
    in.radius = 1e-3;
    const double a = 1.5 * u(rng);  // around the pipe's lower half, and on the floor
    in.position = n % 2 ? Vec3{0.04 * u(rng), 0.0199 * std::sin(a), 0.02 - 0.0199 * std::cos(a)}
                        : Vec3{0.04 * u(rng), 0.04 * u(rng), 1e-3 + 5e-4 * u(rng)};
    in.velocity = Vec3{u(rng), u(rng), u(rng)} * 0.1;
    in.angular_velocity = Vec3{u(rng), u(rng), u(rng)} * 50.0;
    p.add(in, 2500.0);
  }
  neighbor::WallCandidates cand;
  cand.build(p, p.size(), walls, {1, 1}, 1e-3, 0.0);
  ASSERT_GT(cand.size(), 300u);
  std::vector<Vec3> xi_skip(cand.size()), xi_all(cand.size());
  contact::WallBuffer skip, all;
  const double dt = 1e-5;
  std::size_t skipped_looks = 0, touching_steps = 0;
  for (int step = 0; step < 300; ++step) {
    // Random walks of up to 10 um a step (a sphere at 1 m/s moves 10 um).
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += Vec3{u(rng), u(rng), u(rng)} * 5.8e-6;
    for (std::size_t i = 0; i < p.size(); ++i) p.f[i] = p.t[i] = {};
    const auto got = contact::wall_forces(p, cand, walls, table, xi_skip, skip, dt, 0.0);
    const std::vector<Vec3> f = p.f, t = p.t;
    for (std::size_t i = 0; i < p.size(); ++i) p.f[i] = p.t[i] = {};
    all.reset(cand.size());
    const auto want = contact::wall_forces(p, cand, walls, table, xi_all, all, dt, 0.0);
    ASSERT_EQ(got.contacts, want.contacts) << "step " << step;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(f[i], p.f[i]) << "step " << step << " slot " << i;
      ASSERT_EQ(t[i], p.t[i]) << "step " << step << " slot " << i;
    }
    ASSERT_EQ(xi_skip, xi_all) << "step " << step;
    touching_steps += want.contacts;
    for (std::size_t e = 0; e < cand.size(); ++e) skipped_looks += skip.clearance[e] > 0.0;
  }
  EXPECT_GT(touching_steps, 100u * 300u);  // contacts made and broken throughout
  EXPECT_GT(skipped_looks, 100u * 300u);   // and many candidates skipped
}

TEST(PairForces, LookingOnlyAtTheNearPairsChangesNothing) {
  // A loose heap whose beads random-walk for many steps without a list rebuild: the loop that
  // looks only at the pairs found near (and at all of them when some bead has moved half the
  // near skin) gives, step by step, the forces and springs of a loop over every listed pair:
  // both when it measures how far the beads have moved and when it is told a bound on each
  // step's drift instead (then it measures only once the bounds add up to the limit), a bound
  // on the whole drift or one about the heap's common flow.
  contact::PairTable table({{"glass", 2500.0, 5e6, 0.45}});
  test::set_hertz(table, 0, 0, 0.9, 0.3, 0.05);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  state::ParticleStore p;
  for (int n = 0; n < 800; ++n) {
    state::ParticleInit in;
    in.radius = 1e-3 * (1.25 + 0.25 * u(rng));
    in.position = Vec3{u(rng), u(rng), u(rng)} * 0.012;
    in.velocity = Vec3{u(rng), u(rng), u(rng)} * 0.2;
    in.angular_velocity = Vec3{u(rng), u(rng), u(rng)} * 100.0;
    p.add(in, 2500.0);
  }
  const double skin = 1e-3;
  neighbor::VerletList list;
  list.build(p, skin);
  std::vector<Vec3> xi_near(list.pair_count()), xi_all(list.pair_count()),
      xi_bounded(list.pair_count()), xi_flowing(list.pair_count());
  contact::PairBuffer near, all, bounded, flowing;
  near.reset(list.pair_count(), 0.2 * skin);
  bounded.reset(list.pair_count(), 0.2 * skin);
  flowing.reset(list.pair_count(), 0.2 * skin);
  all.reset(list.pair_count(), 0.0);  // no near skin: every pair at every step
  const double dt = 1e-5;
  std::size_t contact_steps = 0;
  // Each bead drifts its own way by up to 5 um a step, so that pairs close in steadily.
  std::vector<Vec3> drift(p.size());
  double step_bound = 0.0;
  for (Vec3& d : drift) {
    d = Vec3{u(rng), u(rng), u(rng)} * 2.9e-6;
    step_bound = std::max(step_bound, core::norm(d));
  }
  // And the heap flows as a whole, 20 um a step.
  const Vec3 flow{2e-5, -1e-5, 0.5e-5};
  std::size_t full_passes = 0, flowing_passes = 0, bounded_passes = 0, saved_springs = 0;
  for (int step = 0; step < 200 && !list.needs_rebuild(p); ++step) {
    for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += drift[i] + flow;
    const std::vector<std::uint32_t> near_before = near.near;
    const std::vector<Vec3> flowing_at = flowing.near_at, bounded_at = bounded.near_at;
    for (std::size_t i = 0; i < p.size(); ++i) p.f[i] = p.t[i] = {};
    const auto bounded_got = contact::pair_forces(p, list, table, xi_bounded, bounded, dt, {},
                                                  nullptr, step_bound + core::norm(flow));
    const std::vector<Vec3> bounded_f = p.f, bounded_t = p.t;
    for (std::size_t i = 0; i < p.size(); ++i) p.f[i] = p.t[i] = {};
    const auto flowing_got = contact::pair_forces(p, list, table, xi_flowing, flowing, dt, {},
                                                  nullptr, step_bound, flow);
    const std::vector<Vec3> flowing_f = p.f, flowing_t = p.t;
    for (std::size_t i = 0; i < p.size(); ++i) p.f[i] = p.t[i] = {};
    const auto got = contact::pair_forces(p, list, table, xi_near, near, dt, {});
    const std::vector<Vec3> f = p.f, t = p.t;
    for (std::size_t i = 0; i < p.size(); ++i) p.f[i] = p.t[i] = {};
    const auto want = contact::pair_forces(p, list, table, xi_all, all, dt, {});
    ASSERT_EQ(got.contacts, want.contacts) << "step " << step;
    ASSERT_EQ(bounded_got.contacts, want.contacts) << "step " << step;
    ASSERT_EQ(flowing_got.contacts, want.contacts) << "step " << step;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(f[i], p.f[i]) << "step " << step << " slot " << i;
      ASSERT_EQ(t[i], p.t[i]) << "step " << step << " slot " << i;
      ASSERT_EQ(bounded_f[i], p.f[i]) << "step " << step << " slot " << i;
      ASSERT_EQ(bounded_t[i], p.t[i]) << "step " << step << " slot " << i;
      ASSERT_EQ(flowing_f[i], p.f[i]) << "step " << step << " slot " << i;
      ASSERT_EQ(flowing_t[i], p.t[i]) << "step " << step << " slot " << i;
    }
    ASSERT_EQ(xi_near, xi_all) << "step " << step;
    ASSERT_EQ(xi_bounded, xi_all) << "step " << step;
    ASSERT_EQ(xi_flowing, xi_all) << "step " << step;
    ASSERT_LT(near.near.size(), list.pair_count()) << "step " << step;
    // Only the pass's contacts have springs: saving those alone saves every spring.
    contact::SavedPairs among, every;
    ASSERT_FALSE(near.contacts.empty()) << "step " << step;  // else save() scans every pair
    among.save(list, p.id, xi_near, near.contacts);
    every.save(list, p.id, xi_near);
    ASSERT_EQ(among.size(), every.size()) << "step " << step;
    for (std::size_t s = 0; s < every.size(); ++s) {
      ASSERT_EQ(among.entries()[s].key, every.entries()[s].key) << "step " << step;
      ASSERT_EQ(among.entries()[s].xi, every.entries()[s].xi) << "step " << step;
    }
    saved_springs += every.size();
    contact_steps += want.contacts;
    full_passes += near.near != near_before;
    flowing_passes += flowing.near_at != flowing_at;
    bounded_passes += bounded.near_at != bounded_at;
  }
  EXPECT_GT(contact_steps, 100u * 80u);
  EXPECT_GT(saved_springs, 100u * 80u);
  EXPECT_GT(full_passes, 4u);  // the near pairs were found again several times
  // Found again as the beads move relative to the flow, not as the heap moves: at 20 um a
  // step it moves the limit, half the near skin, every 5 steps.
  EXPECT_LT(full_passes, 20u);
  EXPECT_LE(flowing_passes, full_passes + 1);
  EXPECT_LE(bounded_passes, full_passes + 1);
}
