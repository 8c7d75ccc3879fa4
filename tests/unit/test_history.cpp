// Contact history keyed by ids: saved and restored across list rebuilds.

#include <gtest/gtest.h>

#include <vector>

#include "talus/contact/history.hpp"

using namespace talus;
using core::Vec3;

TEST(History, PairKeyIsSymmetricAndOrientationFlips) {
  EXPECT_EQ(contact::pair_key(3, 7), contact::pair_key(7, 3));
  EXPECT_NE(contact::pair_key(3, 7), contact::pair_key(3, 8));
  EXPECT_EQ(contact::pair_orientation(3, 7), 1.0);
  EXPECT_EQ(contact::pair_orientation(7, 3), -1.0);
}

TEST(History, RestoreMatchesKeysAndZeroesNewContacts) {
  const std::vector<std::uint64_t> old_keys = {contact::pair_key(0, 1), contact::pair_key(1, 2),
                                               contact::pair_key(2, 5)};
  const std::vector<double> old_orient = {1.0, 1.0, 1.0};
  const std::vector<Vec3> old_xi = {{1e-6, 0, 0}, {}, {0, 2e-6, 0}};
  contact::SavedHistory saved;
  saved.save(old_keys, old_xi, old_orient);
  EXPECT_EQ(saved.size(), 2u);  // a zero spring is not worth keeping

  // New list: pair (5, 2) now listed the other way round, (0, 1) unchanged, (3, 4) new.
  const std::vector<std::uint64_t> keys = {contact::pair_key(3, 4), contact::pair_key(5, 2),
                                           contact::pair_key(0, 1)};
  const std::vector<double> orient = {1.0, contact::pair_orientation(5, 2), 1.0};
  std::vector<Vec3> xi(3, Vec3{9, 9, 9});
  saved.restore(keys, orient, xi);
  EXPECT_EQ(xi[0], Vec3{});
  EXPECT_EQ(xi[1], (Vec3{0, -2e-6, 0}));
  EXPECT_EQ(xi[2], (Vec3{1e-6, 0, 0}));
}

TEST(History, WallKeysSeparateWallsAndParticles) {
  EXPECT_NE(contact::wall_key(0, 0, 5), contact::wall_key(1, 0, 5));
  EXPECT_NE(contact::wall_key(0, 0, 5), contact::wall_key(0, 0, 6));
  EXPECT_NE(contact::wall_key(0, 1, 5), contact::wall_key(0, 0, 5));
}
