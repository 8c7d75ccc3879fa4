// A wall of several primitives gives a sphere one contact per primitive it touches: a bead
// resting in a right-angled V-groove of two facets is held by two normal forces of
// m g / sqrt(2) each (the two sides at 45 degrees carry its weight between them), and each
// contact keeps its own tangential spring, by its facet, across a rebuild and a checkpoint.

#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace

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
