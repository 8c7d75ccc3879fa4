// A mesh wall pushes a sphere once per side it touches: a bead resting in a right-angled
// V-groove of two facets is held by two normal forces of m g / sqrt(2) each (the two sides at
// 45 degrees carry its weight between them), and each contact keeps its own tangential
// spring, by its facet, across a rebuild and a checkpoint. On a flat sheet of thousands of
// facets a bead rolls and slides as on the analytic plane, to rounding: one contact where
// facets meet, and its spring carried from facet to facet (without it, rolling down an incline
// would slip at every edge). Over a convex ridge, one contact.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "support.hpp"

using namespace talus;
using core::Vec3;

namespace {

constexpr double kR = 0.0015, kG = 9.81;

// The groove along x: its two sides z = -y and z = y, one facet each, meeting at the x axis.
geometry::Wall groove() {
  geometry::Wall w;
  w.name = "groove";
  w.shape = geometry::TriangleMesh::make({
      {{-0.05, 0, 0}, {0.05, 0, 0}, {0, -0.05, 0.05}},
      {{-0.05, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0.05}},
  });
  return w;
}

// A bead dropped into the groove from just above where it rests; `spin` about the groove.
engine::Simulation bead_in_groove(double friction, double spin = 0.0) {
  auto s = test::make_sim(test::glass_table(0.5, friction), {groove()}, 1e-5, {0, 0, -kG});
  s.add_particle({0, 0, kR, {0, 0, kR * std::sqrt(2.0) + 1e-5}, {}, {spin, 0, 0}});
  return s;
}

// The plane z = 0 over [0, 0.4] x [-0.03, 0.03] m as a grid of 2 mm squares, two facets
// each, its inner points moved at random by up to 0.4 mm in the plane: 12,000 facets of
// unequal shapes, fans of 4 to 8 around a vertex.
geometry::Wall sheet() {
  geometry::Wall w;
  w.name = "sheet";
  w.shape =
      geometry::TriangleMesh::make(test::facet_sheet(200, 30, 0.002, {0, -0.03, 0}, 0.0004, 17));
  return w;
}

// A bead on the floor z = 0 (the sheet or the plane) from x = 0.02 m with velocity v0, under
// gravity tilted by `tilt` down +x; its state after 0.15 s.
struct Rolled {
  Vec3 x, v, w;
  std::size_t contacts_max = 0;
};
Rolled roll(const geometry::Wall& floor, double tilt, Vec3 v0) {
  const Vec3 g{kG * std::sin(tilt), 0.0, -kG * std::cos(tilt)};
  auto s = test::make_sim(test::glass_table(0.5, 0.5), {floor}, 1e-5, g);
  s.add_particle({0, 0, kR, {0.02, 0.001, kR - 1e-7}, v0, {}});
  Rolled out;
  while (s.time() < 0.15) {
    s.step();
    out.contacts_max = std::max(out.contacts_max, s.contact_count());
  }
  out.x = s.particles().x[0];
  out.v = s.velocity(0);
  out.w = s.angular_velocity(0);
  return out;
}

}  // namespace

TEST(MeshWalls, ABeadRollsAndSlidesOnASheetOfFacetsAsOnThePlane) {
  geometry::Wall plane;
  plane.shape = geometry::Plane{{0, 0, 0}, {0, 0, 1}};
  const geometry::Wall mesh = sheet();
  // Rolling without slip down 20 degrees (tan 20 < 7/2 mu): the spring holds the static
  // friction all the way, across some 40 facets; and sliding at 0.6 m/s until it rolls.
  for (const auto& [tilt, v0] :
       {std::pair{20.0 * M_PI / 180.0, Vec3{}}, std::pair{0.0, Vec3{0.6, 0.05, 0.0}}}) {
    const Rolled a = roll(plane, tilt, v0), b = roll(mesh, tilt, v0);
    EXPECT_EQ(b.contacts_max, 1u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(b.x[k], a.x[k], 1e-12) << tilt << " " << k;
      EXPECT_NEAR(b.v[k], a.v[k], 1e-10) << tilt << " " << k;
      EXPECT_NEAR(b.w[k], a.w[k], 1e-7) << tilt << " " << k;
    }
    if (tilt > 0.0) {
      // And as theory has it: a = 5/7 g sin(theta), from rest.
      const double s = 0.5 * 5.0 / 7.0 * kG * std::sin(tilt) * 0.15 * 0.15;
      EXPECT_NEAR(b.x.x - 0.02, s, 0.01 * s);
    } else {
      // Sliding ends at 5/7 of the initial speed, rolling.
      EXPECT_NEAR(core::norm(b.v), 5.0 / 7.0 * core::norm(v0), 2e-3 * core::norm(v0));
    }
  }
}

TEST(MeshWalls, ABeadOnAConvexRidgeIsPushedOnce) {
  // Two facets a side meeting along x at 160 degrees; the bead straight above the ridge line,
  // just touching it, is pushed straight up, once, not once a side.
  const double slope = std::tan(10.0 * M_PI / 180.0);
  geometry::Wall ridge;
  ridge.shape = geometry::TriangleMesh::make({
      {{-0.01, 0, 0}, {0.01, 0, 0}, {0.01, -0.01, -0.01 * slope}},
      {{-0.01, 0, 0}, {0.01, -0.01, -0.01 * slope}, {-0.01, -0.01, -0.01 * slope}},
      {{-0.01, 0, 0}, {0.01, 0.01, -0.01 * slope}, {0.01, 0, 0}},
      {{-0.01, 0, 0}, {-0.01, 0.01, -0.01 * slope}, {0.01, 0.01, -0.01 * slope}},
  });
  auto s = test::make_sim(test::glass_table(0.5, 0.3), {ridge}, 1e-5, {0, 0, -kG});
  s.add_particle({0, 0, kR, {0.001, 0.0, kR - 1e-6}, {}, {}});
  s.step();
  std::vector<engine::WallContact> contacts;
  s.for_each_wall_contact([&](const engine::WallContact& c) { contacts.push_back(c); });
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_NEAR(contacts[0].normal.z, -1.0, 1e-12);
  EXPECT_NEAR(contacts[0].overlap, 1e-6, 1e-8);
}

TEST(MeshWalls, ABeadInAVGrooveRestsOnBothFacets) {
  // Without friction: with it the springs loaded as the bead settled hold part of its weight,
  // and the split between normal and tangential forces depends on how it came to rest.
  engine::Simulation s = bead_in_groove(0.0);
  while (s.time() < 0.1) s.step();
  const double m = s.particles().mass[0];
  std::vector<engine::WallContact> contacts;
  s.for_each_wall_contact([&](const engine::WallContact& c) { contacts.push_back(c); });
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(s.contact_count(), 2u);
  for (std::uint32_t k = 0; k < 2; ++k) {
    const engine::WallContact& c = contacts[k];
    EXPECT_EQ(c.i, 0u);
    EXPECT_EQ(c.wall, 0u);
    EXPECT_EQ(c.primitive, k);
    // The facet pushes along its normal, away from the wall, with half the weight's share.
    EXPECT_NEAR(core::norm(c.force), m * kG / std::sqrt(2.0), 1e-6 * m * kG) << k;
    EXPECT_NEAR(core::dot(c.force, c.normal), -core::norm(c.force), 1e-9 * m * kG) << k;
    EXPECT_GT(c.overlap, 0.0);
  }
  // The sides are mirror images: so are their normals, and the forces carry the weight.
  EXPECT_NEAR(contacts[0].normal.y, -contacts[1].normal.y, 1e-12);
  const Vec3 sum = contacts[0].force + contacts[1].force;
  EXPECT_NEAR(sum.z, m * kG, 1e-6 * m * kG);
  EXPECT_NEAR(s.particles().x[0].y, 0.0, 1e-12);
}

TEST(MeshWalls, EachFacetKeepsItsOwnSpringAcrossARebuild) {
  // Settling with friction, the bead loads a spring along each side, mirror images of each
  // other: one keyed by the other's facet would be put back pointing the wrong way.
  engine::Simulation s = bead_in_groove(0.3);
  for (int n = 0; n < 1000; ++n) s.step();
  const std::vector<Vec3> before = s.wall_history();
  ASSERT_EQ(before.size(), 2u);
  ASSERT_GT(core::norm(before[0]), 1e-8);
  EXPECT_LT(before[0].y * before[1].y, 0.0);
  s.rebuild_wall_candidates();
  EXPECT_EQ(s.wall_history(), before);
}

TEST(MeshWalls, ARestoredBeadOnFacetsGoesOnBitForBit) {
  engine::Simulation a = bead_in_groove(0.3, 20.0);
  for (int n = 0; n < 300; ++n) a.step();
  core::ArchiveWriter w;
  a.save(w);
  engine::Simulation b = bead_in_groove(0.3);
  core::ArchiveReader r(w.data());
  b.restore(r);
  for (int n = 0; n < 300; ++n) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.particles().x[0], b.particles().x[0]);
  EXPECT_EQ(a.particles().w[0], b.particles().w[0]);
  EXPECT_EQ(a.wall_history(), b.wall_history());
}
