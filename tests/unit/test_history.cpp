// Contact history keyed by ids: saved and restored across list rebuilds.

#include <gtest/gtest.h>

#include <vector>

#include "talus/contact/history.hpp"
#include "talus/neighbor/wall_candidates.hpp"

using namespace talus;
using core::Vec3;

TEST(History, PairKeyIsSymmetricAndOrientationFlips) {
  EXPECT_EQ(neighbor::pair_key(3, 7), neighbor::pair_key(7, 3));
  EXPECT_NE(neighbor::pair_key(3, 7), neighbor::pair_key(3, 8));
  EXPECT_EQ(neighbor::pair_orientation(3, 7), 1.0);
  EXPECT_EQ(neighbor::pair_orientation(7, 3), -1.0);
}

// Wall springs follow their particle by id through a re-order and a removal; a spring whose
// key no longer matches (another wall, another primitive) and a new candidate start at zero.
TEST(History, WallSpringsFollowTheirParticle) {
  using neighbor::wall_key;
  state::ParticleStore p;
  for (std::uint32_t k = 0; k < 4; ++k) p.add({0, 0, 0.001, {0.01 * k, 0, 0}, {}, {}}, 2500.0);
  // Candidates: particle ids 0, 1, 2 on wall 0, id 1 on wall 1 too; id 2's spring is zero.
  const std::vector<std::uint64_t> old_keys = {wall_key(0, 0), wall_key(0, 1), wall_key(0, 2),
                                               wall_key(4, 1)};
  const std::vector<Vec3> old_xi = {{1e-6, 0, 0}, {0, 2e-6, 0}, {}, {0, 0, 3e-6}};
  contact::SavedWalls saved;
  saved.save(old_keys, old_xi);
  EXPECT_EQ(saved.size(), 3u);  // a zero spring is not worth keeping

  // The particles re-ordered (ids 3, 1, 0 in slots 0, 1, 2) and id 2 gone. New candidates:
  // id 1 on wall 1 (now touching its primitive 4, surface 5), id 0 and id 1 on wall 0, id 3 on
  // wall 0.
  std::vector<char> gone(4, 0);
  gone[2] = 1;
  p.remove_flagged(gone);
  p.permute(std::vector<std::uint32_t>{2, 1, 0});
  ASSERT_EQ(p.id, (std::vector<std::uint32_t>{3, 1, 0}));
  const std::vector<std::uint32_t> particle = {1, 2, 1, 0};
  const std::vector<std::uint64_t> keys = {wall_key(5, 1), wall_key(0, 0), wall_key(0, 1),
                                           wall_key(0, 3)};
  std::vector<Vec3> xi(4, Vec3{9, 9, 9});
  saved.restore(p, particle, keys, xi);
  EXPECT_EQ(xi[0], Vec3{});
  EXPECT_EQ(xi[1], (Vec3{1e-6, 0, 0}));
  EXPECT_EQ(xi[2], (Vec3{0, 2e-6, 0}));
  EXPECT_EQ(xi[3], Vec3{});
}

TEST(History, WallKeysSeparateSurfacesAndParticles) {
  using neighbor::wall_key;
  EXPECT_NE(wall_key(0, 5), wall_key(1, 5));
  EXPECT_NE(wall_key(0, 5), wall_key(0, 6));
  // All 32 bits of the surface count: facets 2^16 apart are different contacts.
  EXPECT_NE(wall_key(70000, 5), wall_key(70000 - 65536, 5));
  EXPECT_NE(wall_key(0xffffffffu, 0xffffffffu), wall_key(0x7fffffffu, 0xffffffffu));
}

TEST(History, WallPrimitivesAreNumberedAcrossTheWalls) {
  // A plane, a mesh of three facets, a plane: surfaces 0, then 1 to 3, then 4.
  std::vector<geometry::Wall> walls(3);
  walls[0].shape = geometry::Plane{{0, 0, 0}, {0, 0, 1}};
  walls[1].shape = geometry::TriangleMesh::make({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                                                 {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                                 {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}});
  walls[2].shape = geometry::Plane{{0, 0, 1}, {0, 0, -1}};
  EXPECT_EQ(neighbor::WallCandidates::first_primitive(walls),
            (std::vector<std::uint32_t>{0, 1, 4}));
}
