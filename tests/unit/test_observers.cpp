// Observers: their triggers, the step loop calling them only when a trigger fires, and
// checkpoints that keep their states by name.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support.hpp"
#include "talus/engine/observer.hpp"
#include "talus/engine/runner.hpp"
#include "talus/engine/trigger.hpp"
#include "talus/output/segregation_writer.hpp"

using namespace talus;

namespace {

// Counts its calls and the steps they came at; keeps a tally that a checkpoint must restore.
class Counter : public engine::Observer {
 public:
  Counter(std::string name, engine::Trigger trigger) : Observer(trigger), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  void observe(const engine::Simulation& sim) override { steps.push_back(sim.step_count()); }
  void save(core::ArchiveWriter& out) const override { out.put_vector(steps); }
  void restore(core::ArchiveReader& in) override { in.get_vector(steps); }
  std::vector<std::uint64_t> steps;

 private:
  std::string name_;
};

std::vector<std::uint64_t> fired(engine::Trigger t, double dt, int steps) {
  std::vector<std::uint64_t> at;
  for (int s = 0; s <= steps; ++s) {
    if (t.fire(static_cast<std::uint64_t>(s), s * dt, dt))
      at.push_back(static_cast<std::uint64_t>(s));
  }
  return at;
}

}  // namespace

TEST(Trigger, EveryNStepsCountsFromStepZero) {
  EXPECT_EQ(fired(engine::Trigger::every_steps(3), 1e-3, 10),
            (std::vector<std::uint64_t>{0, 3, 6, 9}));
  EXPECT_EQ(fired(engine::Trigger::every_step(), 1e-3, 3),
            (std::vector<std::uint64_t>{0, 1, 2, 3}));
}

TEST(Trigger, AnIntervalWaitsForItsEventThenFiresAtTheFirstStepOnEachMultiple) {
  engine::Trigger t = engine::Trigger::interval(0.0025);
  EXPECT_TRUE(fired(t, 1e-3, 10).empty());  // idle until started
  t.start(0.0031);
  // 0.0031, 0.0056, 0.0081: the first steps at or after them are 3 (within half a step), 6, 8.
  EXPECT_EQ(fired(t, 1e-3, 10), (std::vector<std::uint64_t>{3, 6, 8}));
}

TEST(Observers, TheLoopCallsAnObserverOnlyWhenItsTriggerFires) {
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-5);
  s.add_particle({0, 0, 0.001, {0, 0, 0}, {0.1, 0, 0}, {}});
  Counter every("every", engine::Trigger::every_step());
  Counter fifth("fifth", engine::Trigger::every_steps(5));
  std::vector<engine::Observer*> observers{&every, &fifth};
  engine::run_until(s, 20 * 1e-5, observers);
  EXPECT_EQ(every.steps.size(), 21u);  // before the first step, and after each of 20
  EXPECT_EQ(fifth.steps, (std::vector<std::uint64_t>{0, 5, 10, 15, 20}));
}

TEST(Observers, CheckpointsKeepTheirStatesByName) {
  Counter a("vtk", engine::Trigger::every_steps(2)), b("monitor-0", engine::Trigger::interval(0.1));
  a.steps = {0, 2, 4};
  b.trigger().start(0.3);
  b.steps = {7};
  core::ArchiveWriter out;
  const std::vector<const engine::Observer*> saved{&a, &b};
  engine::save_observers(out, saved);

  // Restored in another order, each finds its own state and its trigger's.
  Counter b2("monitor-0", engine::Trigger::interval(0.1)),
      a2("vtk", engine::Trigger::every_steps(2));
  {
    core::ArchiveReader in(out.data());
    const std::vector<engine::Observer*> run{&b2, &a2};
    engine::restore_observers(in, run);
    EXPECT_TRUE(in.at_end());
  }
  EXPECT_EQ(a2.steps, a.steps);
  EXPECT_EQ(b2.steps, b.steps);
  EXPECT_FALSE(b2.trigger().fire(1, 0.29, 0.001));  // started at 0.3, as saved
  EXPECT_TRUE(b2.trigger().fire(2, 0.3, 0.001));

  // A run without one of the saved outputs, or with one that was not saved, is refused.
  auto refused = [&](std::vector<engine::Observer*> run, const std::string& what) {
    core::ArchiveReader in(out.data());
    try {
      engine::restore_observers(in, run);
      ADD_FAILURE() << "restored; expected: " << what;
    } catch (const core::ArchiveError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  Counter only("vtk", engine::Trigger::every_steps(2));
  refused({&only}, "the output 'monitor-0', which this run does not have");
  Counter extra("trajectory", engine::Trigger::every_step());
  Counter a3("vtk", engine::Trigger::every_steps(2)),
      b3("monitor-0", engine::Trigger::interval(0.1));
  refused({&a3, &b3, &extra}, "no saved state for the output 'trajectory'");
}

namespace {

// A jittered 6 x 6 x 6 grid of 2 mm beads 1.98 mm apart: every neighbour pair overlaps by
// about 1 %, no gravity.
engine::Simulation packed_grid() {
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-6);
  std::uint32_t seed = 5;
  auto jitter = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return (static_cast<double>(seed >> 8) / 16777216.0 - 0.5) * 1e-5;
  };
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      for (int c = 0; c < 6; ++c)
        s.add_particle({0,
                        0,
                        0.001,
                        {0.00198 * a + jitter(), 0.00198 * b + jitter(), 0.00198 * c + jitter()},
                        {jitter() * 1e3, 0, 0},
                        {}});
  return s;
}

// Each particle's force summed from the contacts an observer sees, in list order (as the
// pair loop sums them on one thread).
std::vector<core::Vec3> forces_from_contacts(const engine::Simulation& s) {
  std::vector<core::Vec3> f(s.particles().size());
  s.for_each_pair_contact([&](const engine::PairContact& c) {
    f[c.i] += c.force;
    f[c.j] -= c.force;
  });
  return f;
}

}  // namespace

TEST(Observers, PairContactsCarryTheForcesOfTheStep) {
  engine::Simulation s = packed_grid();
  for (int step = 0; step < 3; ++step) s.step();
  const auto& p = s.particles();
  std::size_t contacts = 0;
  s.for_each_pair_contact([&](const engine::PairContact& c) {
    ++contacts;
    EXPECT_EQ(c.branch, p.x[c.j] - p.x[c.i]);
    EXPECT_LT(core::norm(c.branch), p.radius[c.i] + p.radius[c.j]);
  });
  EXPECT_EQ(contacts, s.contact_count());  // no walls here
  EXPECT_EQ(contacts, 3u * 5u * 36u);      // the grid's neighbour pairs
  const std::vector<core::Vec3> f = forces_from_contacts(s);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(f[i], p.f[i]) << "particle " << i;
}

TEST(Observers, PairContactsSurviveARemovalByTheirNewSlots) {
  engine::Simulation s = packed_grid();
  s.step();
  // The forces each pair of ids carried before, and the ids taken out.
  std::map<std::pair<std::uint32_t, std::uint32_t>, core::Vec3> before;
  const auto& p = s.particles();
  s.for_each_pair_contact([&](const engine::PairContact& c) {
    before[{p.id[c.i], p.id[c.j]}] = c.force;
  });
  std::vector<char> flag(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); i += 7) flag[i] = 1;
  std::vector<char> gone_id(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) gone_id[p.id[i]] = flag[i];
  s.remove_particles(flag);
  std::size_t after = 0;
  s.for_each_pair_contact([&](const engine::PairContact& c) {
    ++after;
    const auto it = before.find({p.id[c.i], p.id[c.j]});
    ASSERT_NE(it, before.end());
    EXPECT_EQ(c.force, it->second);
    EXPECT_EQ(c.branch, p.x[c.j] - p.x[c.i]);
  });
  std::size_t kept = 0;
  for (const auto& [ids, f] : before) kept += !gone_id[ids.first] && !gone_id[ids.second];
  EXPECT_EQ(after, kept);
  EXPECT_GT(after, 0u);
  EXPECT_LT(after, before.size());
}

namespace {

// Five beads apart on a floor, pressed into it a little, under gravity: a contact each.
engine::Simulation beads_on_floor() {
  auto s = test::make_sim(test::glass_table(0.5, 0.3), {test::floor_wall()}, 1e-6, {0, 0, -9.81});
  for (int k = 0; k < 5; ++k)
    s.add_particle({0, 0, 0.001, {0.005 * k, 0, 0.001 - 1e-6 * (k + 1)}, {0.01 * k, 0, 0}, {}});
  return s;
}

}  // namespace

TEST(Observers, WallContactsCarryTheForcesOfTheStep) {
  engine::Simulation s = beads_on_floor();
  for (int step = 0; step < 3; ++step) s.step();
  const auto& p = s.particles();
  std::vector<core::Vec3> f(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) f[i] = core::Vec3{0, 0, -9.81} * p.mass[i];
  std::size_t contacts = 0;
  s.for_each_wall_contact([&](const engine::WallContact& c) {
    ++contacts;
    EXPECT_EQ(c.wall, 0u);
    EXPECT_EQ(c.primitive, 0u);
    EXPECT_EQ(c.normal, (core::Vec3{0, 0, -1}));
    EXPECT_NEAR(c.overlap, p.radius[c.i] - p.x[c.i].z, 1e-18);
    EXPECT_GT(c.force.z, 0.0);
    f[c.i] += c.force;
  });
  EXPECT_EQ(contacts, 5u);
  EXPECT_EQ(contacts, s.contact_count());
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(f[i], p.f[i]) << "particle " << i;
}

TEST(Observers, WallContactsSurviveARemovalByTheirNewSlots) {
  engine::Simulation s = beads_on_floor();
  s.step();
  const auto& p = s.particles();
  std::vector<core::Vec3> by_id(p.size());
  s.for_each_wall_contact([&](const engine::WallContact& c) { by_id[p.id[c.i]] = c.force; });
  std::vector<char> flag(p.size(), 0);
  flag[1] = flag[3] = 1;
  s.remove_particles(flag);
  std::vector<std::uint32_t> ids;
  s.for_each_wall_contact([&](const engine::WallContact& c) {
    ids.push_back(p.id[c.i]);
    EXPECT_EQ(c.force, by_id[p.id[c.i]]);
  });
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0, 2, 4}));
}

TEST(Observers, SegregationSeriesAgainstHandValues) {
  // Two small beads at z = 1 and 3 cm, one large at 6 cm and a fixed one (left out): the mean
  // heights 2 and 6 cm, a separation of 4 cm; kinetic energy 1/2 m v^2 + 1/5 m r^2 w^2.
  auto s = test::make_sim(test::glass_table(0.9, 0.3), {}, 1e-6);
  s.add_particle({0, 0, 0.001, {0.0, 0.0, 0.01}, {1.0, 0.0, 0.0}, {}});
  s.add_particle({0, 0, 0.001, {0.1, 0.0, 0.03}, {}, {0.0, 10.0, 0.0}});
  s.add_particle({1, 0, 0.0015, {0.2, 0.0, 0.06}, {0.0, 2.0, 0.0}, {}});
  state::ParticleInit glued{1, 0, 0.0015, {0.3, 0.0, -0.05}, {}, {}};
  glued.fixed = true;
  s.add_particle(glued);
  output::SegregationSpec spec;
  spec.labels = {"glass_2mm", "glass_3mm"};
  spec.cell = 0.009;
  const output::SegregationWriter w(std::filesystem::temp_directory_path(), spec);
  const output::SegregationRow r = w.sample(s);
  EXPECT_DOUBLE_EQ(r.mean_height[0], 0.02);
  EXPECT_DOUBLE_EQ(r.mean_height[1], 0.06);
  EXPECT_DOUBLE_EQ(r.separation, 0.04);
  const auto& p = s.particles();
  EXPECT_DOUBLE_EQ(r.translational, 0.5 * p.mass[0] * 1.0 + 0.5 * p.mass[2] * 4.0);
  EXPECT_DOUBLE_EQ(r.rotational, 0.2 * p.mass[1] * 0.001 * 0.001 * 100.0);
  // Every bead in a cell of its own: no mix to measure.
  EXPECT_TRUE(std::isnan(r.lacey));
}
