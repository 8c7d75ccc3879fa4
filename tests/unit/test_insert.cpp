// Beads in and out: size distributions against their laws, insertion by count, mass, volume
// fraction and rate (exact to within a bead, no overlaps), outlets and sensors accounting for
// every bead, and the case file's [[insert]], [[outlets]] and [[sensors]] and its checks of the
// initial state.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "support.hpp"
#include "talus/config/case_file.hpp"
#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/engine/runner.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/insert/insertion.hpp"
#include "talus/insert/outlet.hpp"
#include "talus/output/sensor_writer.hpp"
#include "talus/run/bead_flow.hpp"
#include "talus/run/check_report.hpp"
#include "talus/run/run_case.hpp"

using namespace talus;
using insert::SizeDistribution;
using Basis = SizeDistribution::Basis;

namespace {

constexpr double kMedian = 2.5e-3, kGsd = 1.25;

// A lognormal wide enough (4.5 geometric standard deviations each side) that its cut-offs move
// no quantile measurably.
SizeDistribution wide_lognormal(Basis basis) {
  const double s = std::pow(kGsd, 4.5);
  return SizeDistribution::lognormal(kMedian, kGsd, kMedian / s, kMedian * s, basis);
}

// The standard normal CDF.
double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

TEST(SizeDistribution, LognormalQuantilesAreTheLaw) {
  // By mass: the median and d84 = median * gsd of the mass; the share below d is Phi(ln(d /
  // median) / ln gsd).
  const SizeDistribution m = wide_lognormal(Basis::kMass);
  EXPECT_NEAR(m.mass_quantile(0.5) / kMedian, 1.0, 1e-4);
  EXPECT_NEAR(m.mass_quantile(phi(1.0)) / (kMedian * kGsd), 1.0, 1e-4);
  for (double d : {2e-3, 2.5e-3, 3.1e-3})
    EXPECT_NEAR(m.mass_below(d), phi(std::log(d / kMedian) / std::log(kGsd)), 1e-4) << d;
  // Hatch and Choate (1929): a lognormal's number median is its mass median times
  // exp(-3 ln^2 gsd), whichever basis it was given in.
  const double shift = std::exp(3.0 * std::pow(std::log(kGsd), 2));
  EXPECT_NEAR(m.number_quantile(0.5) * shift / kMedian, 1.0, 2e-4);
  const SizeDistribution n = wide_lognormal(Basis::kNumber);
  EXPECT_NEAR(n.number_quantile(0.5) / kMedian, 1.0, 1e-4);
  EXPECT_NEAR(n.mass_quantile(0.5) / (kMedian * shift), 1.0, 2e-4);
  // The mean volume by number: exp(3 mu + 9 s^2 / 2) (pi / 6) for ln d ~ N(mu, s^2).
  const double s = std::log(kGsd);
  EXPECT_NEAR(
      n.mean_volume() / (std::numbers::pi / 6.0 * std::exp(3.0 * std::log(kMedian) + 4.5 * s * s)),
      1.0, 1e-3);
}

TEST(SizeDistribution, NormalUniformAndSieveTable) {
  const SizeDistribution n =
      SizeDistribution::normal(3e-3, 0.2e-3, 2e-3, 4e-3, Basis::kNumber);  // 5 sd each side
  EXPECT_NEAR(n.number_quantile(0.5), 3e-3, 1e-7);
  EXPECT_NEAR(n.number_below(3.2e-3), phi(1.0), 1e-4);
  const SizeDistribution u = SizeDistribution::uniform(1e-3, 3e-3, Basis::kMass);
  EXPECT_NEAR(u.mass_below(2.5e-3), 0.75, 1e-12);
  // A sieve table: the share below each sieve as given, linear between; its classes are the
  // sieves.
  const SizeDistribution t =
      SizeDistribution::table({{1e-3, 0.0}, {2e-3, 0.3}, {2.5e-3, 0.3}, {4e-3, 1.0}});
  EXPECT_DOUBLE_EQ(t.mass_below(2e-3), 0.3);
  EXPECT_NEAR(t.mass_below(3.25e-3), 0.65, 1e-12);
  EXPECT_EQ(t.class_bounds().size(), 4u);
  EXPECT_THROW(SizeDistribution::table({{1e-3, 0.0}, {2e-3, 0.9}}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution::table({{2e-3, 0.0}, {1e-3, 1.0}}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution::lognormal(1e-3, 0.9, 1e-4, 1e-2, Basis::kMass),
               std::invalid_argument);
}

TEST(SizeSampler, EachClassHoldsItsShareToWithinOneBead) {
  // To within one bead of the largest size: the share of every class moves with each bead.
  const SizeDistribution law =
      SizeDistribution::lognormal(kMedian, kGsd, 1.5e-3, 4e-3, Basis::kMass);
  insert::SizeSampler s(law, 42);
  const std::vector<double> share = s.class_shares();
  const double bead = core::sphere_mass(0.5 * law.max(), 2500.0);
  double total = 0.0;
  std::vector<double> diameters;
  for (int n = 0; n < 20000; ++n) {
    const double d = s.peek();
    ASSERT_GE(d, law.min());
    ASSERT_LE(d, law.max());
    const double m = core::sphere_mass(0.5 * d, 2500.0);
    s.commit(m);
    total += m;
    diameters.push_back(d);
    for (std::size_t k = 0; k < share.size(); ++k) {
      ASSERT_LE(std::fabs(s.class_mass()[k] - share[k] * total), bead)
          << "class " << k << " after " << n + 1 << " beads";
    }
  }
  // Within the classes the sizes go by number: the number median is the law's, to the
  // sampling error of 20,000 beads (about 1 %).
  std::nth_element(diameters.begin(), diameters.begin() + 10000, diameters.end());
  EXPECT_NEAR(diameters[10000] / law.number_quantile(0.5), 1.0, 0.01);
}

namespace {

// A closed box of glass planes, 4 cm by 4 cm by 8 cm, gravity down.
engine::Simulation boxed_sim() {
  std::vector<geometry::Wall> walls;
  const core::Vec3 lo{0, 0, 0}, hi{0.04, 0.04, 0.08};
  for (int a = 0; a < 3; ++a) {
    core::Vec3 n;
    n[a] = 1.0;
    for (const auto& [at, normal] : {std::pair{lo, n}, std::pair{hi, n * -1.0}}) {
      geometry::Wall w;
      w.shape = geometry::Plane{at, normal};
      walls.push_back(w);
    }
  }
  return test::make_sim(test::glass_table(0.5, 0.3), std::move(walls), 2e-5, {0, 0, -9.81});
}

insert::InsertSpec box_insert(insert::InsertSpec::Amount amount, double target) {
  insert::InsertSpec s;
  s.key = "insert[0]";
  // Reaching 1 mm into the walls: the beads must keep clear of them.
  s.region = insert::Shape::box({-0.001, -0.001, -0.001}, {0.041, 0.041, 0.05});
  s.amount = amount;
  s.target = target;
  insert::InsertSpecies a, b;
  a.species = 0;
  a.density = b.density = 2500.0;
  a.fraction = 0.3;
  a.sizes = SizeDistribution::single(3e-3);
  b.species = 1;
  b.fraction = 0.7;
  b.sizes = SizeDistribution::lognormal(2e-3, 1.2, 1.5e-3, 2.5e-3, Basis::kMass);
  s.species = {a, b};
  return s;
}

// No two beads overlap, none reaches into a wall or out of the region.
void expect_clear(const engine::Simulation& sim, const insert::Shape& region) {
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(region.holds(p.x[i], p.radius[i])) << i;
    for (const geometry::Wall& w : sim.walls())
      EXPECT_GE(geometry::nearest_at(w, p.x[i], 0.0).distance, p.radius[i]) << i;
    for (std::size_t j = 0; j < i; ++j)
      ASSERT_GE(core::norm(p.x[i] - p.x[j]), p.radius[i] + p.radius[j]) << i << " " << j;
  }
}

double largest_bead_mass(const insert::InsertSpec& s) {
  return core::sphere_mass(0.5 * s.largest_diameter(), 2500.0);
}

}  // namespace

TEST(Insertion, ACountAMassAndAVolumeFractionGoInExactly) {
  using Amount = insert::InsertSpec::Amount;
  {
    engine::Simulation sim = boxed_sim();
    const insert::InsertSpec spec = box_insert(Amount::kCount, 1500);
    insert::Insertion in(spec);
    in.update(sim);
    EXPECT_EQ(sim.particles().size(), 1500u);
    expect_clear(sim, insert::Shape::box({0, 0, 0}, {0.04, 0.04, 0.05}));
    // The split by mass: each species within a bead of its share.
    const double total = in.inserted()[0].mass + in.inserted()[1].mass;
    EXPECT_NEAR(in.inserted()[0].mass, 0.3 * total, largest_bead_mass(spec));
    EXPECT_TRUE(in.finished());
  }
  for (const auto& [amount, target] :
       {std::pair{Amount::kMass, 0.02}, std::pair{Amount::kVolumeFraction, 0.2}}) {
    engine::Simulation sim = boxed_sim();
    const insert::InsertSpec spec = box_insert(amount, target);
    insert::Insertion in(spec);
    in.update(sim);
    const double due = amount == Amount::kMass ? target : spec.fraction_mass();
    if (amount == Amount::kVolumeFraction) {
      EXPECT_NEAR(due, 0.2 * 0.042 * 0.042 * 0.051 * 2500.0, 1e-12);
    }
    for (std::size_t k = 0; k < 2; ++k) {
      // To within half a bead of the species (the next one would overshoot by more).
      const double d = spec.species[k].sizes.max();
      EXPECT_LE(std::fabs(in.inserted()[k].mass - spec.species[k].fraction * due),
                0.5 * core::sphere_mass(0.5 * d, 2500.0))
          << k;
    }
    expect_clear(sim, insert::Shape::box({0, 0, 0}, {0.04, 0.04, 0.05}));
  }
}

TEST(Insertion, ARegionTooFullIsRefusedNamingTheEntry) {
  engine::Simulation sim = boxed_sim();
  insert::Insertion in(box_insert(insert::InsertSpec::Amount::kCount, 40000));
  try {
    in.update(sim);
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.key(), "insert[0]");
    EXPECT_NE(std::string(e.what()).find("too full for a random fill"), std::string::npos)
        << e.what();
  }
}

TEST(Insertion, ARateInsertsWhatIsDueAndResumesExactly) {
  auto spec = box_insert(insert::InsertSpec::Amount::kRate, 0.05);  // kg/s
  spec.region = insert::Shape::box({0.002, 0.002, 0.06}, {0.038, 0.038, 0.078});
  spec.start = 0.001;
  spec.stop = 0.04;
  spec.interval = 0.002;
  engine::Simulation sim = boxed_sim();
  insert::Insertion in(spec);
  core::ArchiveWriter saved;
  for (int step = 0; step < 3000; ++step) {
    sim.step();
    in.update(sim);
    if (step == 1000) {
      sim.save(saved);
      in.save(saved);
    }
    // The mass due so far, each species within half a bead of its share.
    for (std::size_t k = 0; k < 2; ++k) {
      const double d = spec.species[k].sizes.max();
      ASSERT_LE(spec.species[k].fraction * in.due_mass() - in.inserted()[k].mass,
                0.5 * core::sphere_mass(0.5 * d, 2500.0) + 1e-15)
          << step;
    }
  }
  EXPECT_TRUE(in.finished());
  EXPECT_NEAR(in.due_mass(), 0.05 * 0.039, 1e-12);
  // Restored at step 1000, it goes on to the same beads.
  engine::Simulation again = boxed_sim();
  insert::Insertion in2(spec);
  core::ArchiveReader r(saved.data());
  again.restore(r);
  in2.restore(r);
  for (int step = 1001; step < 3000; ++step) {
    again.step();
    in2.update(again);
  }
  ASSERT_EQ(again.particles().size(), sim.particles().size());
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    EXPECT_EQ(again.particles().x[i], sim.particles().x[i]) << i;
    EXPECT_EQ(again.particles().radius[i], sim.particles().radius[i]) << i;
  }
}

TEST(Insertion, AChuteSectionOnACurvedBaseHoldsItsBeadsAndItsVolume) {
  // A half pipe of radius R on a concave arc of 0.5 m (so n is measured from a base that
  // bends), filled to a solid fraction of 0.2 between n = 10 mm and the rim over 0.1 m of it.
  constexpr double kR = 0.04, kN0 = 0.01, kS0 = 0.05, kS1 = 0.15;
  geometry::ChuteSpec c;
  c.length = 0.3;
  c.inclination_deg = 30.0;
  c.section =
      std::make_shared<const geometry::CrossSection>(geometry::CrossSection::semicircle(kR));
  c.base =
      std::make_shared<const geometry::BaseProfile>(geometry::BaseProfile::arc(0.5, true, 0.3));
  const geometry::Chute chute(c);
  const insert::Shape region = insert::Shape::chute_section(c.section, c.base, kS0, kS1, kN0, kR);
  // The circular segment between n = kN0 and the centre: R^2 acos(1 - n0 / R) less the
  // triangle, subtracted from the half disc.
  const double h = kR - kN0;
  const double below = kR * kR * std::acos(h / kR) - h * std::sqrt(kR * kR - h * h);
  EXPECT_NEAR(region.volume(), (kS1 - kS0) * (0.5 * std::numbers::pi * kR * kR - below),
              1e-4 * region.volume());
  engine::Simulation sim =
      test::make_sim(test::glass_table(0.5, 0.3), chute.walls(), 2e-5, chute.gravity());
  insert::InsertSpec spec = box_insert(insert::InsertSpec::Amount::kVolumeFraction, 0.2);
  spec.region = region;
  insert::Insertion in(spec);
  in.update(sim);
  const auto& p = sim.particles();
  ASSERT_GT(p.size(), 500u);
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Inside the pipe about its axis at the local base's elevation, and in the stretch.
    const double n = p.x[i].z - c.base->elevation(p.x[i].x);
    EXPECT_LE(std::hypot(p.x[i].y, n - kR), kR - p.radius[i] + 1e-12) << i;
    EXPECT_GE(n - p.radius[i], kN0) << i;
    EXPECT_LE(n + p.radius[i], kR) << i;
    EXPECT_GE(p.x[i].x - p.radius[i], kS0) << i;
    EXPECT_LE(p.x[i].x + p.radius[i], kS1) << i;
    solid += core::sphere_volume(p.radius[i]);
  }
  expect_clear(sim, region);
  // The fraction asked for, to within the largest bead.
  EXPECT_NEAR(solid / region.volume(), 0.2, core::sphere_volume(1.5e-3) / region.volume() + 2e-3);
}

TEST(Outlet, TakesOutAndRecordsEveryBeadAndSensorsCountThem) {
  // Beads dropped in a column with no floor: a sensor plane at z = 0 counts them going down,
  // an outlet below it takes them out.
  engine::Simulation sim = test::make_sim(test::glass_table(0.5, 0.3), {}, 2e-5, {0, 0, -9.81});
  for (int k = 0; k < 50; ++k) {
    state::ParticleInit p;
    p.radius = 1e-3;
    p.position = {0.003 * (k % 7), 0.003 * (k / 7), 0.01 + 0.0001 * k};
    sim.add_particle(p);
  }
  insert::OutletSpec spec;
  spec.plane = true;
  spec.point = {0, 0, -0.01};
  spec.normal = {0, 0, -1};
  insert::Outlet outlet(spec);
  output::SensorWriter sensor("/tmp", 0.01, {{"floor", {0, 0, 0}, {0, 0, -1}, 0.0}}, {"glass_2mm"});
  engine::Updater* updaters[] = {&outlet};
  engine::Observer* observers[] = {&sensor};
  engine::run_until(sim, 0.1, engine::Loop{updaters, observers, {}, false, nullptr});
  EXPECT_EQ(sim.particles().size(), 0u);
  ASSERT_EQ(outlet.records().size(), 50u);
  for (const insert::OutletRecord& r : outlet.records()) {
    EXPECT_LT(r.position.z, -0.01);
    EXPECT_LT(r.velocity.z, 0.0);
  }
  EXPECT_EQ(sensor.count()[0], 50);
  EXPECT_NEAR(sensor.mass()[0], 50 * core::sphere_mass(1e-3, 2500.0), 1e-15);
}

TEST(Outlet, SteadyRateIsTheSlopeOfTheMiddle) {
  // 1 g every 10 ms (0.1 kg/s), a burst at the start and a trickle at the end left out.
  std::vector<double> t, m;
  for (int k = 0; k < 5; ++k) t.push_back(0.0), m.push_back(0.01);
  for (int k = 0; k < 200; ++k) t.push_back(0.1 + 0.01 * k), m.push_back(0.001);
  for (int k = 0; k < 5; ++k) t.push_back(10.0 + k), m.push_back(0.0001);
  EXPECT_NEAR(insert::steady_rate(t, m), 0.1, 1e-9);
  EXPECT_EQ(insert::steady_rate({0.0}, {1.0}), 0.0);
}

namespace {

const std::string kPlain = R"([simulation]
time_step = 2e-5
end_time = 0.01

[[materials]]
name = "glass"
density = 2500.0
youngs_modulus = 5e6
poisson_ratio = 0.45

[[contacts]]
between = ["glass", "glass"]
restitution = 0.9
friction = 0.3
)";

void expect_refused(const std::string& text, const std::string& key, const std::string& part) {
  try {
    config::parse_case(text, "case.toml");
    ADD_FAILURE() << "no error; expected " << part;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(CaseFile, InsertOutletsAndSensorsAreReadAndChecked) {
  const std::string insert = kPlain + R"(
[[insert]]
region = { type = "cylinder", start = [0.0, 0.0, 0.0], end = [0.0, 0.0, 0.05], radius = 0.02 }
rate = 0.1
mass = 0.05
velocity = [0.0, 0.0, -0.5]
species = [ { material = "glass", diameter = 0.003, mass_fraction = 0.5 },
            { material = "glass", distribution = "lognormal", median = 0.002, geometric_sd = 1.2, mass_fraction = 0.5 } ]

[[outlets]]
region = { type = "box", lo = [-0.1, -0.1, -0.2], hi = [0.1, 0.1, -0.1] }

[[sensors]]
name = "mid"
point = [0.0, 0.0, -0.05]
normal = [0.0, 0.0, -1.0]
)";
  const config::Case c = config::parse_case(insert, "case.toml");
  ASSERT_EQ(c.inserts.size(), 1u);
  const insert::InsertSpec& s = c.inserts[0];
  EXPECT_EQ(s.amount, insert::InsertSpec::Amount::kRate);
  EXPECT_DOUBLE_EQ(s.stop, 0.5);  // 0.05 kg at 0.1 kg/s
  ASSERT_EQ(c.species.size(), 2u);
  EXPECT_NEAR(c.species[1].min_diameter, 0.002 / std::pow(1.2, 3), 1e-15);
  EXPECT_EQ(state::species_label(c.species[1], "glass"), "glass_1.15741-3.456mm");
  ASSERT_EQ(c.outlets.size(), 1u);
  EXPECT_EQ(c.outlets[0].name, "outlet_1");
  EXPECT_FALSE(c.outlets[0].plane);
  EXPECT_TRUE(std::any_of(c.outputs.begin(), c.outputs.end(),
                          [](const config::Output& o) { return o.name == "sensors"; }));
  // The domain covers the insertion region.
  EXPECT_LE(c.settings.domain_lo.z, -1.0);
  // talus check: a count placed at the start is in the species table's count column.
  const config::Case at_once = config::parse_case(
      test::replace_once(test::replace_once(insert, "rate = 0.1\n", "count = 40\n"),
                         "mass = 0.05\n", ""),
      "case.toml");
  const std::string report = run::check_report(at_once);
  std::size_t counted = 0;
  for (const char* label : {"glass_3mm ", "glass_1.15741-3.456mm "}) {
    const std::size_t at = report.find(label);
    ASSERT_NE(at, std::string::npos) << report;
    std::istringstream row(report.substr(at + std::string(label).size()));
    double diameter = 0.0;
    std::size_t count = 0;
    row >> diameter >> count;
    counted += count;
  }
  EXPECT_EQ(counted, 40u) << report;

  expect_refused(test::replace_once(insert, "mass = 0.05\n", ""), "insert[0].stop",
                 "a rate needs its end");
  expect_refused(test::replace_once(insert, "rate = 0.1\n", "count = 10\n"), "insert[0].count",
                 "give one of count");
  expect_refused(test::replace_once(insert, "\"lognormal\"", "\"gamma\""),
                 "insert[0].species[1].distribution", "unknown distribution 'gamma'");
  expect_refused(test::replace_once(insert, "geometric_sd = 1.2", "geometric_sd = 0.8"),
                 "insert[0].species[1].geometric_sd", "must be > 1");
  expect_refused(test::replace_once(insert, "mass_fraction = 0.5 },\n", "mass_fraction = 0.6 },\n"),
                 "insert[0].species", "add up to 1.1");
  expect_refused(test::replace_once(insert, "type = \"box\"", "type = \"sphere\""),
                 "outlets[0].region.type", "unknown region 'sphere'");
  expect_refused(
      test::replace_once(insert, "normal = [0.0, 0.0, -1.0]\n", "normal = [0.0, 0.0, 0.0]\n"),
      "sensors[0].normal", "non-zero");
  // A sieve table, its shares from 0 to 1.
  const std::string sieve = test::replace_once(
      insert, "distribution = \"lognormal\", median = 0.002, geometric_sd = 1.2,",
      "distribution = \"table\", sieve = [[0.001, 0.0], [0.002, 0.4], [0.003, 1.0]],");
  EXPECT_EQ(config::parse_case(sieve, "case.toml").species[1].min_diameter, 0.001);
  expect_refused(test::replace_once(sieve, "[0.003, 1.0]", "[0.003, 0.9]"),
                 "insert[0].species[1].sieve", "from 0");
  // A chute's section is a region of a chute case only.
  expect_refused(
      test::replace_once(
          insert,
          "type = \"cylinder\", start = [0.0, 0.0, 0.0], end = [0.0, 0.0, 0.05], radius = 0.02",
          "type = \"section\", s = [0.1, 0.2]"),
      "insert[0].region.type", "unknown region 'section'; allowed: box, cylinder");
}

TEST(CaseFile, AChuteSectionIsARegionOfAChuteCase) {
  const std::string paper =
      test::read_text(std::string(TALUS_SOURCE_DIR) + "/examples/paper-chute.toml") + R"(
[[insert]]
region = { type = "section", s = [0.05, 0.25], n = [0.02, 0.075] }
mass = 0.01
start = 0.5
species = [ { material = "glass", diameter = 0.0025 } ]
)";
  const config::Case c = config::parse_case(paper, "case.toml");
  ASSERT_EQ(c.inserts.size(), 1u);
  const insert::Shape& r = c.inserts[0].region;
  EXPECT_EQ(r.kind, insert::Shape::Kind::kSection);
  EXPECT_EQ(r.lo.x, 0.05);
  EXPECT_EQ(r.hi.x, 0.25);
  EXPECT_EQ(r.n_lo, 0.02);
  EXPECT_EQ(r.n_hi, 0.075);
  EXPECT_EQ(c.chute_input().inserts.size(), 1u);
  // Without n, from the base to the rim.
  const config::Case whole =
      config::parse_case(test::replace_once(paper, ", n = [0.02, 0.075]", ""), "case.toml");
  EXPECT_EQ(whole.inserts[0].region.n_lo, 0.0);
  EXPECT_EQ(whole.inserts[0].region.n_hi, 0.075);
  expect_refused(test::replace_once(paper, "s = [0.05, 0.25]", "s = [0.05, 1.5]"),
                 "insert[0].region.s", "must lie in the chute, in [0, 1.3] m");
  expect_refused(test::replace_once(paper, "n = [0.02, 0.075]", "n = [0.02, 0.09]"),
                 "insert[0].region.n", "between the base and the rim");
  expect_refused(test::replace_once(paper, "s = [0.05, 0.25]", "s = [0.25, 0.05]"),
                 "insert[0].region.s", "from < to");
  // A chute wall of a material with no [[contacts]] entry with the beads is refused at once.
  expect_refused(
      test::replace_once(paper, "material = \"glass_wall\"   #", "material = \"steel\"   #") +
          "\n[[materials]]\nname = \"steel\"\ndensity = 7800.0\n"
          "youngs_modulus = 2e8\npoisson_ratio = 0.3\n",
      "contacts", "no [[contacts]] entry between 'glass' and 'steel'");
}

TEST(CaseFile, OverlapsInTheInitialStateAreRefusedAndMetresChecked) {
  // Two [[particles]] overlapping through the periodic boundary along x.
  const std::string periodic = kPlain + R"(
[simulation.periodic]
axes = ["x"]
lo = [0.0, -0.05, -0.05]
hi = [0.02, 0.05, 0.05]

[[particles]]
material = "glass"
diameter = 0.002
position = [0.0005, 0.0, 0.0]

[[particles]]
material = "glass"
diameter = 0.002
position = [0.0195, 0.0, 0.0]
)";
  expect_refused(periodic, "particles[1].position", "through the periodic boundary");
  // A dump whose beads overlap by 10 % of a diameter: refused, naming both atoms and why.
  const std::string dump = test::temp_file(
      "talus_test_insert", "overlap.dump",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 "
      "1\nITEM: ATOMS id type x y z radius\n1 1 0 0 0 0.001\n2 1 0.0018 0 0 0.001\n3 1 0.01 0 "
      "0 0.001\n");
  const std::string with_dump = kPlain + "\n[initial_state]\nfile = \"" + dump +
                                "\"\nformat = \"lammps-dump\"\ntypes = [ { type = 1, material = "
                                "\"glass\" } ]\n";
  expect_refused(with_dump, "initial_state.file",
                 "atom 2 of the dump overlaps atom 1 of the dump by 0.0002 m (10 %");
  // The overlap of a bead resting under its weight (far below a thousandth of a diameter)
  // is a state saved mid-run, and passes.
  const std::string resting = test::temp_file(
      "talus_test_insert", "resting.dump",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 "
      "1\nITEM: ATOMS id type x y z radius\n1 1 0 0 0 0.001\n2 1 0.0019999 0 0 0.001\n");
  EXPECT_NO_THROW(config::parse_case(test::replace_once(with_dump, dump, resting), "case.toml"));
  // A diameter of metres where millimetres were meant is a warning.
  const config::Case big = config::parse_case(
      kPlain +
          "\n[[particles]]\nmaterial = \"glass\"\ndiameter = 2.0\nposition = [0.0, 0.0, "
          "0.0]\n",
      "case.toml");
  ASSERT_FALSE(big.warnings.empty());
  EXPECT_NE(big.warnings.back().find("did you mean mm?"), std::string::npos) << big.warnings.back();
}
