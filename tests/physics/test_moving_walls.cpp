// Walls that move, against rigid-body theory:
// - a sphere put at rest on a belt moving at V ends up rolling at 2V/7 (its angular momentum
//   about the contact point is conserved while friction acts there: m r v + I w = 0 relative
//   to the belt, with I = 2/5 m r^2, gives v_rel = -5/7 V);
// - a sphere at the bottom of a turning drum comes to spin with the wall, w = Omega R / r, and
//   stays at the bottom (no rolling resistance: no torque to hold it up the wall), with the
//   analytic cylinder and with a cylinder of 96 facets alike;
// - a sphere on a floor shaken vertically below 1 g (Gamma = A (2 pi f)^2 / g = 0.5) rides
//   it, and above 1 g (Gamma = 2) leaves it;
// - a drum restored from a checkpoint mid-turn goes on bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support.hpp"

using namespace talus;
using core::Vec3;

namespace {

constexpr double kR = 0.0015, kG = 9.81;
constexpr double kPi = std::numbers::pi;

geometry::Wall moving_floor(geometry::Motion m) {
  geometry::Wall w = test::floor_wall();
  w.motion = m;
  return w;
}

// The drum: radius 20 mm along x over [-5, 5] mm, turning at Omega about x (from t = 0).
constexpr double kDrum = 0.02, kOmega = 3.0;
geometry::Motion drum_turn() {
  geometry::Motion m;
  m.kind = geometry::Motion::Kind::kRotate;
  m.axis_point = {0, 0, 0};
  m.axis = {1, 0, 0};
  m.angular_velocity = kOmega;
  return m;
}
geometry::Wall analytic_drum() {
  geometry::Wall w;
  w.shape = geometry::Cylinder{{-0.005, 0, 0}, {1, 0, 0}, 0.01, kDrum, false, {}};
  w.motion = drum_turn();
  return w;
}
// The same drum as 96 facets a turn, two per strip, its vertices on the circle: the faces are
// closer to the axis by R (1 - cos(pi / 48)), 0.04 mm at most.
geometry::Wall faceted_drum() {
  const int n = 96;
  std::vector<geometry::Facet> f;
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * kPi * k / n, a1 = 2 * kPi * (k + 1) / n;
    const Vec3 p0{-0.005, kDrum * std::cos(a0), kDrum * std::sin(a0)};
    const Vec3 p1{-0.005, kDrum * std::cos(a1), kDrum * std::sin(a1)};
    const Vec3 q0 = p0 + Vec3{0.01, 0, 0}, q1 = p1 + Vec3{0.01, 0, 0};
    f.push_back({p0, p1, q1});
    f.push_back({p0, q1, q0});
  }
  geometry::Wall w;
  w.shape = geometry::TriangleMesh::make(std::move(f));
  w.motion = drum_turn();
  return w;
}

engine::Simulation drum_with_bead(const geometry::Wall& drum) {
  auto s = test::make_sim(test::glass_table(0.5, 0.5), {drum}, 1e-5, {0, 0, -kG});
  s.add_particle({0, 0, kR, {0.0, 0.0, -(kDrum - kR) + 1e-6}, {}, {}});
  return s;
}

}  // namespace

TEST(MovingWalls, ABeadPutOnABeltEndsRollingAtTwoSeventhsOfItsSpeed) {
  geometry::Motion belt;
  belt.kind = geometry::Motion::Kind::kTranslate;
  belt.velocity = {0.5, 0.0, 0.0};
  auto s = test::make_sim(test::glass_table(0.5, 0.3), {moving_floor(belt)}, 1e-5, {0, 0, -kG});
  s.add_particle({0, 0, kR, {0, 0, kR - 1e-6}, {}, {}});
  while (s.time() < 0.3) s.step();
  // Friction mu g brings the slip (5/7 V) to nothing in 5/7 V / (7/2 mu g) = 0.035 s.
  EXPECT_NEAR(s.velocity(0).x, 2.0 / 7.0 * 0.5, 1e-3 * 0.5);
  EXPECT_NEAR(s.velocity(0).y, 0.0, 1e-9);
  // Rolling on the belt: the bead's lowest point, v + w x (-r z), moves with it.
  EXPECT_NEAR(s.velocity(0).x - s.angular_velocity(0).y * kR, 0.5, 1e-3 * 0.5);
  // The belt moved 0.15 m under it, and its distance is unchanged: the bead stays on.
  EXPECT_NEAR(s.particles().x[0].z, kR, 2e-6);
}

TEST(MovingWalls, ABeadInATurningDrumSpinsWithItsWall) {
  for (const bool faceted : {false, true}) {
    engine::Simulation s = drum_with_bead(faceted ? faceted_drum() : analytic_drum());
    // It rocks about the bottom as it comes to roll with the wall (nothing damps a rolling
    // sphere's swing but the spring's damping), so its spin swings about Omega R / r (the
    // mean over part of a swing, within 5 %), and all the while it rolls on the wall without
    // slip, its surface where it touches moving with the wall's: to 0.1 % on the cylinder,
    // to 10 % on the facets, whose edges it rocks over.
    double spin = 0.0, slip_max = 0.0, angle_max = 0.0;
    int n = 0;
    while (s.time() < 0.8) {
      s.step();
      if (s.time() < 0.4) continue;
      const Vec3 x = s.particles().x[0];
      const Vec3 out = core::normalized(Vec3{0, x.y, x.z});  // from the axis through the bead
      const Vec3 touch = x + out * kR;
      const Vec3 bead = s.velocity(0) + core::cross(s.angular_velocity(0), out * kR);
      const Vec3 wall = core::cross(Vec3{kOmega, 0, 0}, touch);
      slip_max = std::max(slip_max, core::norm(bead - wall));
      angle_max = std::max(angle_max, std::fabs(std::atan2(x.y, -x.z)));
      spin += s.angular_velocity(0).x;
      ++n;
    }
    const double want = kOmega * kDrum / kR;
    EXPECT_NEAR(spin / n, want, 0.05 * want);
    EXPECT_LT(slip_max, (faceted ? 0.1 : 1e-3) * kOmega * kDrum);
    EXPECT_LT(angle_max, 0.1);  // within 6 degrees of the bottom
  }
}

TEST(MovingWalls, ABeadRidesAFloorShakenBelowOneG) {
  for (const double gamma : {0.5, 2.0}) {
    geometry::Motion shake;
    shake.kind = geometry::Motion::Kind::kOscillate;
    shake.axis = {0, 0, 1};
    shake.frequency = 20.0;
    shake.amplitude = gamma * kG / std::pow(2 * kPi * shake.frequency, 2);
    auto s = test::make_sim(test::glass_table(0.5, 0.3), {moving_floor(shake)}, 1e-5, {0, 0, -kG});
    s.add_particle({0, 0, kR, {0, 0, kR - 1e-7}, {}, {}});
    // The floor starts at its full speed A 2 pi f: the first bounce passes, then the bead
    // rides from 0.1 s (below 1 g).
    double gap_max = 0.0;
    while (s.time() < 0.3) {
      s.step();
      if (s.time() < 0.1) continue;
      const double floor = shake.pose(s.time()).shift.z;
      gap_max = std::max(gap_max, s.particles().x[0].z - kR - floor);
    }
    if (gamma < 1.0)
      EXPECT_LT(gap_max, 1e-6) << "below 1 g the bead stays on the floor";
    else
      EXPECT_GT(gap_max, 0.5 * shake.amplitude) << "above 1 g it is thrown off";
  }
}

TEST(MovingWalls, ATurningDrumRestoredGoesOnBitForBit) {
  engine::Simulation a = drum_with_bead(faceted_drum());
  for (int n = 0; n < 3000; ++n) a.step();
  core::ArchiveWriter w;
  a.save(w);
  engine::Simulation b = drum_with_bead(faceted_drum());
  core::ArchiveReader r(w.data());
  b.restore(r);
  for (int n = 0; n < 3000; ++n) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.particles().x[0], b.particles().x[0]);
  EXPECT_EQ(a.particles().w[0], b.particles().w[0]);
  EXPECT_EQ(a.wall_history(), b.wall_history());
}
