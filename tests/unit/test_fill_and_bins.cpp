// Composition, random fill, and the measurements of PHYSICS.md section 5 against
// hand-computed values.

#include <gtest/gtest.h>

#include "talus/chute/chute_output.hpp"

#include <cmath>
#include <memory>

#include "talus/chute/collection.hpp"
#include "talus/core/constants.hpp"
#include "talus/insert/composition.hpp"
#include "talus/insert/random_fill.hpp"
#include "talus/measure/segregation.hpp"

using namespace talus;
using core::Vec3;

namespace {
std::vector<insert::MixSpecies> paper_mix() {
  return {{0, 0, 0.002, 2500.0, 0.3, nullptr}, {1, 0, 0.003, 2500.0, 0.7, nullptr}};
}
}  // namespace

TEST(Composition, CountsFollowTheVolumeFractions) {
  const auto mix = paper_mix();
  const double v2 = core::sphere_volume(0.001), v3 = core::sphere_volume(0.0015);
  const auto n = insert::counts_for_volume(mix, 1e-4);
  EXPECT_EQ(n[0], static_cast<std::size_t>(std::llround(0.3e-4 / v2)));  // 7162
  EXPECT_EQ(n[1], static_cast<std::size_t>(std::llround(0.7e-4 / v3)));  // 4951
  EXPECT_NEAR(insert::volume_fraction(mix, n, 0), 0.3, 1e-4);
  // By count: exact total, volume split 0.3 : 0.7 to within one particle.
  const auto c = insert::counts_for_total(mix, 5000);
  EXPECT_EQ(c[0] + c[1], 5000u);
  EXPECT_NEAR(insert::volume_fraction(mix, c, 0), 0.3, 2.0 * v3 / (c[0] * v2 + c[1] * v3));
  // By mass: 0.1 kg of glass is 4e-5 m^3.
  const auto m = insert::counts_for_mass(mix, 0.1);
  EXPECT_EQ(m, insert::counts_for_volume(mix, 4e-5));
}

TEST(RandomFill, NoOverlapsInsideTheRegionExactComposition) {
  const auto mix = paper_mix();
  const std::vector<std::size_t> counts{700, 300};
  insert::Region region{{0.0, -0.04, 0.0}, {0.1, 0.04, 0.04}, [](const Vec3& x, double r) {
                          return std::hypot(x.y, x.z - 0.04) < 0.04 - r && x.z < 0.04 - r &&
                                 x.x > r && x.x < 0.1 - r;
                        }};
  state::ParticleStore existing;
  existing.add({0, 0, 0.0015, {0.05, 0.0, 0.01}, {}, {}}, 2500.0);
  core::Rng rng(3);
  const auto placed = insert::random_fill(mix, counts, region, existing, rng);
  ASSERT_EQ(placed.size(), 1000u);
  std::size_t small = 0;
  for (const auto& p : placed) small += p.species == 0;
  EXPECT_EQ(small, 700u);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    EXPECT_TRUE(region.contains(placed[i].position, placed[i].radius));
    EXPECT_GE(core::norm(placed[i].position - existing.x[0]), placed[i].radius + 0.0015);
    for (std::size_t j = i + 1; j < placed.size(); ++j)
      ASSERT_GE(core::norm(placed[i].position - placed[j].position),
                placed[i].radius + placed[j].radius);
  }
  // Well mixed: the small share of the first and second halves placed are alike.
  std::size_t first_half = 0;
  for (std::size_t i = 0; i < 500; ++i) first_half += placed[i].species == 0;
  EXPECT_NEAR(first_half / 500.0, 0.7, 0.08);
}

TEST(RandomFill, TooFullIsAFillError) {
  const auto mix = paper_mix();
  insert::Region region{{0, 0, 0}, {0.006, 0.006, 0.006}, [](const Vec3&, double) { return true; }};
  core::Rng rng(1);
  EXPECT_THROW(insert::random_fill(mix, {100, 100}, region, state::ParticleStore{}, rng, 100),
               insert::FillError);
}

TEST(Segregation, PhiAndSAgainstHandValues) {
  // Bins with phi = 0.45, 0.30, 0.15 around phi_bar = 0.3: S = sqrt((0.15^2 + 0 + 0.15^2) / 3).
  EXPECT_NEAR(measure::segregation_intensity({0.45, 0.30, 0.15}, 0.3), std::sqrt(0.045 / 3.0),
              1e-15);
  EXPECT_EQ(measure::segregation_intensity({0.3, 0.3, 0.3}, 0.3), 0.0);
  // Eq. 1 with N_1 = 10 small (2 mm) and N_2 = 5 large (3 mm): 10 * 8 / (10 * 8 + 5 * 27).
  const double v1 = core::sphere_volume(0.001), v2 = core::sphere_volume(0.0015);
  EXPECT_NEAR(measure::small_fraction(10 * v1, 10 * v1 + 5 * v2), 80.0 / 215.0, 1e-14);
}

namespace {
chute::ExitRecord record(double t, std::uint16_t species, double height, double vs = 1.0) {
  chute::ExitRecord r;
  r.time = t;
  r.species = species;
  r.radius = species == 0 ? 0.001 : 0.0015;
  r.mass = core::sphere_mass(r.radius, 2500.0);
  r.height = height;
  r.position = {1.3, 0.0, height};
  r.velocity = {vs, 0.0, 0.0};
  return r;
}
}  // namespace

TEST(Collection, TallyGivesPhiAndS) {
  // Bin 1: 2 small + 1 large; bin 2: 1 large; bin 3: 1 small.
  const std::vector<chute::ExitRecord> recs = {record(0, 0, 0), record(0, 0, 0), record(0, 1, 0),
                                               record(0, 1, 0), record(0, 0, 0)};
  const auto c = chute::tally("test", recs, {0, 0, 0, 1, 2}, 3, 2, measure::SmallRule{}, 0.3);
  const double v1 = core::sphere_volume(0.001), v2 = core::sphere_volume(0.0015);
  EXPECT_NEAR(c.bins[0].phi, 2 * v1 / (2 * v1 + v2), 1e-14);
  EXPECT_EQ(c.bins[1].phi, 0.0);
  EXPECT_EQ(c.bins[2].phi, 1.0);
  EXPECT_EQ(c.bins[0].counts[0], 2u);
  EXPECT_NEAR(c.bins[0].mass, 2 * recs[0].mass + recs[2].mass, 1e-18);
  EXPECT_NEAR(c.segregation_intensity,
              measure::segregation_intensity({c.bins[0].phi, 0.0, 1.0}, 0.3), 1e-15);
}

TEST(Collection, NothingCollectedIsNoDataNotZero) {
  // S = 0 would read as perfectly mixed, phi = 0 as a bin of large beads only.
  EXPECT_TRUE(std::isnan(measure::small_fraction(0.0, 0.0)));
  EXPECT_TRUE(std::isnan(measure::segregation_intensity({}, 0.3)));
  const auto none = chute::tally("test", {}, {}, 3, 2, measure::SmallRule{}, 0.3);
  for (const auto& b : none.bins) EXPECT_TRUE(std::isnan(b.phi));
  EXPECT_TRUE(std::isnan(none.segregation_intensity));
  // One bin empty: its phi is no data, S is over the others.
  const auto some = chute::tally("test", {record(0, 0, 0), record(0, 1, 0)}, {0, 2}, 3, 2,
                                 measure::SmallRule{}, 0.3);
  EXPECT_TRUE(std::isnan(some.bins[1].phi));
  EXPECT_NEAR(some.segregation_intensity, std::sqrt((0.7 * 0.7 + 0.3 * 0.3) / 2.0), 1e-15);
  // The report shows a dash, not a number.
  toml::table col{
      {"segregation_intensity", none.segregation_intensity},
      {"bins",
       toml::array{toml::table{
           {"index", 1}, {"mass", 0.0}, {"counts", toml::table{}}, {"phi", none.bins[0].phi}}}}};
  const toml::table summary{
      {"fill", toml::table{}},
      {"method", "layers"},
      {"collection_methods", toml::table{{"ballistic", col}, {"layers", col}}},
      {"particles", toml::table{}}};
  const std::string r = chute::chute_report(summary);
  EXPECT_NE(r.find("segregation intensity S = — (nothing collected)"), std::string::npos) << r;
  EXPECT_EQ(r.find("S = 0"), std::string::npos) << r;
}

TEST(Collection, LayersSplitTheLocalDepth) {
  // 40 grains crossing at once, heights spread evenly over 0..10 mm: the depth is the 90th
  // percentile of their tops, and the bins are thirds of it.
  std::vector<chute::ExitRecord> recs;
  for (int k = 0; k < 40; ++k) recs.push_back(record(0.5, 1, 0.010 * k / 39.0));
  const auto bins = chute::layer_bins(recs, 3);
  EXPECT_EQ(bins.front(), 0);
  EXPECT_EQ(bins.back(), 2);
  // One grain thrown far above does not move the depth.
  auto high = recs;
  high.push_back(record(0.5, 1, 0.2));
  const auto bins2 = chute::layer_bins(high, 3);
  for (int k = 0; k < 40; ++k) EXPECT_EQ(bins2[k], bins[k]) << k;
}

TEST(Collection, LayersAreSizeNeutralForGrainsOnTheWall) {
  // A single layer of small and large grains, all lying on the wall: one layer, S = 0.
  std::vector<chute::ExitRecord> recs;
  for (int k = 0; k < 60; ++k)
    recs.push_back(k % 2 ? record(0.1, 0, 0.001) : record(0.1, 1, 0.0015));
  const auto bins = chute::layer_bins(recs, 3);
  for (int b : bins) EXPECT_EQ(b, 0);
  const auto c = chute::tally("layers", recs, bins, 3, 2, measure::SmallRule{}, 0.3);
  EXPECT_EQ(c.segregation_intensity, std::fabs(c.bins[0].phi - 0.3));  // empty bins left out
  EXPECT_EQ(c.bins[1].counts[0] + c.bins[1].counts[1], 0u);
}

TEST(Collection, BallisticLandingIsTheProjectile) {
  geometry::ChuteSpec spec;
  spec.length = 1.3;
  spec.inclination_deg = 30.0;
  spec.section =
      std::make_shared<geometry::CrossSection>(geometry::CrossSection::semicircle(0.075));
  spec.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
  const geometry::Chute chute(spec);
  // Leaving the lip at 2 m/s along the chute (30 degrees below horizontal), dropping 0.1 m.
  const auto x = chute::landing_distances({record(0, 0, 0.0, 2.0)}, chute, 0.1);
  const double vx = 2.0 * std::cos(core::kPi / 6), vz = -2.0 * 0.5, g = 9.81;
  const double t = (vz + std::sqrt(vz * vz + 2 * g * 0.1)) / g;
  EXPECT_NEAR(x[0], vx * t, 1e-12);
  EXPECT_EQ(chute::ballistic_bins({0.01, 0.05, 0.2}, {0.03, 0.1}), (std::vector<int>{0, 1, 2}));
}

TEST(Collection, EqualMassWallsSplitTheMass) {
  std::vector<chute::ExitRecord> recs;
  std::vector<double> landing;
  for (int k = 0; k < 90; ++k) {
    recs.push_back(record(0, 1, 0));
    landing.push_back(0.001 * k);
  }
  const auto walls = chute::equal_mass_walls(recs, landing, 3);
  ASSERT_EQ(walls.size(), 2u);
  const auto bins = chute::ballistic_bins(landing, walls);
  EXPECT_EQ(std::count(bins.begin(), bins.end(), 0), 30);
  EXPECT_EQ(std::count(bins.begin(), bins.end(), 1), 30);
  EXPECT_EQ(std::count(bins.begin(), bins.end(), 2), 30);
}

TEST(Segregation, LaceyIndexAgainstHandValues) {
  // Two cells of two beads of equal volume: one cell all of the species, the other none is a
  // complete separation, M = 0; the species spread evenly, one bead in each, is s^2 = 0 and
  // M = 1 / (1 - 1/n) = 2 for n = 2 beads a cell (a perfect mix scores above a random one).
  EXPECT_EQ(measure::lacey_index({{2.0, 2.0, 2}, {0.0, 2.0, 2}}), 0.0);
  EXPECT_DOUBLE_EQ(measure::lacey_index({{1.0, 2.0, 2}, {1.0, 2.0, 2}}), 2.0);
  // One part in four: s0^2 = 3/16; cells at 1/2 and 0 of 2 beads each: s^2 = 1/16, n = 2,
  // M = (3/16 - 1/16) / (3/16 - 3/32) = 4/3.
  EXPECT_DOUBLE_EQ(measure::lacey_index({{1.0, 2.0, 2}, {0.0, 2.0, 2}}), 4.0 / 3.0);
  // No data: none of the species, or a bead a cell.
  EXPECT_TRUE(std::isnan(measure::lacey_index({{0.0, 2.0, 2}, {0.0, 2.0, 2}})));
  EXPECT_TRUE(std::isnan(measure::lacey_index({{1.0, 1.0, 1}, {0.0, 1.0, 1}})));
}
