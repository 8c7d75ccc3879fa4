// The periodic chute (issue 21, item 1): a chute periodic along s (and across t on a flat
// base) with no ends, a roughness that repeats across the seams, a fill placed over the whole
// period clear of its own images, a base no bead falls through, and settling under gravity
// normal to the base before the tilted flow.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "support.hpp"
#include "talus/chute/chute_run.hpp"
#include "talus/chute/flow_regime.hpp"
#include "talus/chute/roughness.hpp"
#include "talus/config/case_file.hpp"
#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/geometry/surface_point.hpp"
#include "talus/geometry/wall_shapes.hpp"

using namespace talus;

namespace {

using test::read_text;

const std::string kFlat =
    read_text(std::string(TALUS_SOURCE_DIR) + "/tests/data/tiny-periodic.toml");

const auto replace = test::replace_once;

// The error a case gives, or "" when it parses.
std::string error_of(const std::string& text) {
  try {
    config::parse_case(text, "p.toml");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

// The least distance between two sphere surfaces, through the periodic images along s (period
// ls) and t (period lt, 0: none): negative where they overlap.
double least_gap(const std::vector<state::ParticleInit>& p, double ls, double lt) {
  double least = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      core::Vec3 d = p[j].position - p[i].position;
      d.x -= ls * std::round(d.x / ls);
      if (lt > 0.0) d.y -= lt * std::round(d.y / lt);
      least = std::min(least, core::norm(d) - p[i].radius - p[j].radius);
    }
  return least;
}

std::vector<state::ParticleInit> all_of(const engine::Simulation& s) {
  std::vector<state::ParticleInit> out;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    state::ParticleInit q;
    q.position = p.x[i];
    q.radius = p.radius[i];
    q.fixed = p.is_fixed(i);
    out.push_back(q);
  }
  return out;
}

}  // namespace

TEST(PeriodicChute, KeysThatDoNotFitAreRefusedByName) {
  EXPECT_NE(error_of(replace(kFlat, "periodic = true\n", "periodic = true\ngate = 0.01\n"))
                .find("chute.gate: a periodic chute has no gate"),
            std::string::npos);
  EXPECT_NE(error_of(kFlat + "\n[collection]\nmethod = \"layers\"\n")
                .find("collection: a periodic chute has no exit"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kFlat, "periodic = true\n", "")).find("chute.cross_section.shape"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kFlat, "depth = 0.02", "fraction = 0.4")).find("fill.fraction"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kFlat, "length = 0.03", "length = 0.01")).find("chute.length"),
            std::string::npos);
  EXPECT_NE(error_of(replace(kFlat, "width = 0.015", "width = 0.005")).find("width"),
            std::string::npos);
  const std::string pipe = replace(kFlat, "{ shape = \"flat\", width = 0.015 }",
                                   "{ shape = \"semicircle\", radius = 0.02 }");
  EXPECT_EQ(error_of(replace(pipe, "depth = 0.02", "fraction = 0.4")), "");
  EXPECT_NE(error_of(replace(pipe, "periodic = true\n",
                             "periodic = true\nbase = { profile = \"arc\", radius = 1.0, "
                             "curvature = \"concave\" }\n"))
                .find("chute.base"),
            std::string::npos);
}

TEST(PeriodicChute, HasNoEndsAndABoxOfItsPeriod) {
  const config::Case c = config::parse_case(kFlat, "p.toml");
  ASSERT_EQ(c.walls.size(), 1u);  // the base plane alone: no upper end, no gate
  EXPECT_TRUE(std::holds_alternative<geometry::Plane>(c.walls[0].shape));
  EXPECT_TRUE(c.settings.box.periodic[0] && c.settings.box.periodic[1]);
  EXPECT_FALSE(c.settings.box.periodic[2]);
  EXPECT_EQ(c.settings.box.length(0), 0.03);
  EXPECT_DOUBLE_EQ(c.settings.box.length(1), 0.015);
  const geometry::Chute chute(c.chute->chute);
  // Past either end of the period and beyond the width, a bead above the base is inside.
  for (const core::Vec3 x : {core::Vec3{-0.001, 0.0, 0.002}, core::Vec3{0.031, 0.0081, 0.002}})
    EXPECT_EQ(chute.classify(x, 0.001), geometry::Place::kInside);
  EXPECT_EQ(chute.classify({0.01, 0.0, -0.0015}, 0.001), geometry::Place::kThroughWall);

  // A half pipe's surface runs on past s = 0 and L: the same nearest point as mid-period.
  const config::Case p = config::parse_case(replace(kFlat, "{ shape = \"flat\", width = 0.015 }",
                                                    "{ shape = \"semicircle\", radius = 0.02 }"),
                                            "p.toml");
  ASSERT_EQ(p.walls.size(), 1u);
  EXPECT_FALSE(p.settings.box.periodic[1]);
  for (const double s : {-0.002, 0.032}) {
    const geometry::SurfacePoint a = geometry::nearest(p.walls[0].shape, {s, 0.012, 0.006});
    const geometry::SurfacePoint b = geometry::nearest(p.walls[0].shape, {0.015, 0.012, 0.006});
    EXPECT_DOUBLE_EQ(a.distance, b.distance);
    EXPECT_DOUBLE_EQ(a.normal.x, 0.0);
  }
}

TEST(PeriodicChute, RoughnessRepeatsAcrossTheSeams) {
  config::Case c = config::parse_case(kFlat, "p.toml");
  for (const bool regular : {false, true}) {
    chute::RoughnessSpec r = *c.chute->roughness;
    r.regular = regular;
    r.coverage = regular ? 0.78 : 0.4;  // dense for each pattern
    const geometry::Chute chute(c.chute->chute);
    const auto spheres = chute::roughness_spheres(chute, r);
    // Coverage as asked within a sphere's share (a whole number of spacings per period).
    const double area = 0.03 * 0.015, disc = core::kPi * 0.0015 * 0.0015;
    EXPECT_NEAR(spheres.size() * disc / area, r.coverage, regular ? 0.2 : disc / area) << regular;
    // No two overlap, also through the seams in s and t.
    EXPECT_GE(least_gap(spheres, 0.03, 0.015), -1e-12) << regular;
  }
}

TEST(PeriodicChute, TheFillIsClearOfItsImagesAndAimsAtTheDepth) {
  const config::Case c = config::parse_case(kFlat, "p.toml");
  std::vector<std::size_t> counts;
  const engine::Simulation s = chute::first_fill(c.chute_input(), counts);
  const auto all = all_of(s);
  EXPECT_GE(least_gap(all, 0.03, 0.015), 0.0);
  // The solid volume aimed at: 0.58 of the bed less the roughness' halves above the base,
  // within one large bead.
  double solid = 0.0;
  for (const auto& p : all)
    if (!p.fixed) solid += core::sphere_volume(p.radius);
  const double expect = (0.58 * 0.015 * 0.02 - 0.3 * 0.003 / 3.0 * 0.015) * 0.03;
  EXPECT_NEAR(chute::periodic_fill_volume(*c.chute), expect, 1e-15);
  EXPECT_NEAR(solid, expect, core::sphere_volume(0.0015));
}

TEST(PeriodicChute, NoBeadFallsThroughTheRoughBaseAndNoneIsLost) {
  const config::Case c = config::parse_case(kFlat, "p.toml");
  const chute::ChuteResult r = chute::run_chute(c.chute_input(), {});
  // Every bead inserted is in the chute at the end: no exit, none escaped.
  EXPECT_TRUE(r.particles.balanced());
  EXPECT_EQ(r.particles.in_chute, r.particles.inserted);
  EXPECT_EQ(r.particles.escaped, 0u);
  EXPECT_TRUE(r.records.empty());
  EXPECT_GT(r.contacts_at_end, r.particles.inserted);  // a bed, not a gas
  EXPECT_LT(r.max_overlap_ratio, 0.2);
}

TEST(PeriodicChute, AFillSettlesUnderGravityNormalToTheBase) {
  // A whole-period monitor's first sample, at the release, finds the settled bed at rest:
  // under the tilted gravity (24 degrees, above the friction angle of 0.3) it would be flowing.
  const std::string text =
      kFlat + "\n[[monitors]]\nposition = 0.015\nthickness = 0.03\ninterval = 0.01\n";
  config::Case c = config::parse_case(
      replace(text, "depth = 0.02", "depth = 0.02\nsettle = { rest_speed = 0.01, max_time = 0.4 }"),
      "p.toml");
  c.end_time = 0.05;
  const chute::ChuteResult r = chute::run_chute(c.chute_input(), {});
  EXPECT_TRUE(r.fill.settled);
  EXPECT_GT(r.release_time, 0.0);
  EXPECT_NEAR(r.fill.achieved_depth, 0.02, 0.004);  // the depth aimed at, within a large bead
  ASSERT_GE(r.monitors.at(0).samples().size(), 2u);
  const auto& first = r.monitors[0].samples().front();
  const auto& later = r.monitors[0].samples().back();
  for (std::size_t k = 0; k < first.mean_velocity.size(); ++k) {
    if (first.count[k] == 0) continue;
    EXPECT_LT(std::fabs(first.mean_velocity[k].x), 0.01) << k;
    EXPECT_GT(later.mean_velocity[k].x, first.mean_velocity[k].x + 0.02) << k;  // then it flows
  }
}

TEST(FlowRegime, ALatticeBedGivesItsExactDepthPackingAndFroudeNumber) {
  // Four layers of a simple cubic lattice of 3 mm beads over the whole period, all moving at
  // u along s: the depth is the top layer's grain tops (4 d), the packing pi/6, the speed u,
  // Fr = u / sqrt(g cos(theta) 4 d), and I the Bagnold estimate of flow_regime.hpp.
  const config::Case c = config::parse_case(kFlat, "p.toml");
  const geometry::Chute chute(c.chute->chute);
  engine::Simulation sim(c.table, c.walls, c.settings);
  const double d = 0.003, u = 0.37;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) {
        state::ParticleInit p;
        p.species = 0;
        p.radius = 0.5 * d;
        p.position = {(i + 0.5) * d, -0.0075 + (j + 0.5) * d, (k + 0.5) * d};
        p.velocity = {u, 0.0, 0.0};
        sim.add_particle(p);
      }
  chute::SectionMonitor m(chute, chute::regime_slab(chute, "bed"), c.species.size(),
                          measure::SmallRule{}, "regime-bed");
  m.set_release_time(0.0);
  m.observe(sim);
  const chute::FlowRegime r = chute::flow_regime(m, chute, "bed");
  EXPECT_EQ(r.samples, 1u);
  EXPECT_NEAR(r.depth, 4 * d, 1e-12);
  EXPECT_NEAR(r.packing, core::kPi / 6.0, 1e-12);
  EXPECT_NEAR(r.speed, u, 1e-12);
  const double gn = 9.81 * std::cos(24.0 * core::kPi / 180.0);
  EXPECT_NEAR(r.froude, u / std::sqrt(gn * 4 * d), 1e-12);
  EXPECT_NEAR(r.inertial, 5.0 * u / (3.0 * 4 * d) * d / std::sqrt(core::kPi / 6.0 * gn * 2 * d),
              1e-12);
  EXPECT_TRUE(r.dense());
}

TEST(PeriodicChute, TheWettedPerimeterOfEachSection) {
  // The wall a bed of depth h covers, which its glued beads' share is taken over.
  const auto circle = geometry::CrossSection::semicircle(0.075);
  EXPECT_NEAR(circle.perimeter_below(0.075), core::kPi * 0.075, 1e-15);
  EXPECT_NEAR(circle.perimeter_below(0.0375), 2.0 * 0.075 * std::acos(0.5), 1e-15);
  EXPECT_NEAR(geometry::CrossSection::rectangle(0.1, 0.05).perimeter_below(0.02), 0.14, 1e-15);
  const auto vee = geometry::CrossSection::vee(45.0, 0.04);
  EXPECT_NEAR(vee.perimeter_below(0.01), 2.0 * std::sqrt(2.0) * 0.01, 1e-15);
  EXPECT_NEAR(vee.perimeter_below(0.1), 2.0 * std::sqrt(2.0) * 0.04, 1e-15);
  EXPECT_EQ(geometry::CrossSection::flat(0.02).perimeter_below(0.01), 0.02);
}
