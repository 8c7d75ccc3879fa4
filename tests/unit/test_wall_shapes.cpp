// Distance and normal from each wall shape, against independent formulas.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "talus/geometry/wall_shapes.hpp"

using namespace talus;
using core::Vec3;

namespace {
void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
}  // namespace

TEST(WallShapes, PlaneIsSignedDistanceAlongNormal) {
  const geometry::Plane p{{1.0, 2.0, 3.0}, core::normalized(Vec3{1.0, 1.0, 0.0})};
  const auto a = p.nearest({2.0, 2.0, 7.0});
  EXPECT_NEAR(a.distance, 1.0 / std::sqrt(2.0), 1e-15);
  const auto b = p.nearest({0.0, 2.0, 0.0});
  EXPECT_NEAR(b.distance, -1.0 / std::sqrt(2.0), 1e-15);
  expect_vec_near(b.normal, p.normal, 1e-15);
}

TEST(WallShapes, PlaneNearestPointsIsNearest) {
  const geometry::Plane p{{1.0, 2.0, 3.0}, core::normalized(Vec3{1.0, -1.0, 0.5})};
  const std::vector<Vec3> x = {{2.0, 2.0, 7.0}, {0.0, 2.0, 0.0}, {1.0, 2.0, 3.0}};
  std::vector<geometry::SurfacePoint> out(x.size(), {9.0, {9, 9, 9}, 9});
  geometry::nearest_points(p, x, out.data());
  for (std::size_t q = 0; q < x.size(); ++q) {
    const geometry::SurfacePoint want = p.nearest(x[q]);
    EXPECT_EQ(out[q].distance, want.distance) << q;
    EXPECT_TRUE(out[q].normal == want.normal) << q;
    EXPECT_EQ(out[q].primitive, want.primitive) << q;
  }
}

TEST(WallShapes, RectangleFaceEdgeAndCorner) {
  const geometry::Rectangle r{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 0.5, 0.25};
  // Over the face: distance is the height, normal is the face normal on that side.
  auto s = r.nearest({0.2, -0.1, 0.3});
  EXPECT_NEAR(s.distance, 0.3, 1e-15);
  expect_vec_near(s.normal, {0.0, 0.0, 1.0}, 1e-15);
  s = r.nearest({0.2, -0.1, -0.3});
  EXPECT_NEAR(s.distance, 0.3, 1e-15);
  expect_vec_near(s.normal, {0.0, 0.0, -1.0}, 1e-15);
  // Beside an edge: distance to the edge line.
  s = r.nearest({0.8, 0.0, 0.4});
  EXPECT_NEAR(s.distance, std::hypot(0.3, 0.4), 1e-15);
  expect_vec_near(s.normal, {0.6, 0.0, 0.8}, 1e-15);
  // Beyond a corner: distance to the corner point.
  s = r.nearest({1.5, 1.25, 0.0});
  EXPECT_NEAR(s.distance, std::hypot(1.0, 1.0), 1e-15);
}

TEST(WallShapes, FullCylinderInsideDistanceIsRadiusMinusRadialDistance) {
  const geometry::Cylinder c{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 2.0, 0.1, false, {}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.09, 0.09), s(0.0, 2.0);
  for (int k = 0; k < 100; ++k) {
    const Vec3 x{s(rng), u(rng), u(rng)};
    const double rho = std::hypot(x.y, x.z);
    if (rho > 0.095) continue;
    const auto sp = c.nearest(x);
    EXPECT_NEAR(sp.distance, 0.1 - rho, 1e-14);
    // Normal points from the wall towards the axis.
    expect_vec_near(sp.normal, Vec3{0.0, -x.y / rho, -x.z / rho}, 1e-12);
  }
}

TEST(WallShapes, HalfPipeBelowTheRimAndBeyondIt) {
  // Half pipe along +x, radius R = 0.075, open upwards (+z): the paper's chute section.
  const double R = 0.075;
  const geometry::Cylinder c{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 1.3, R, true, {0.0, 0.0, 1.0}};
  // Inside, below the axis: distance R - rho, at any angle of the lower half.
  for (double phi = -80.0; phi <= 80.0; phi += 10.0) {
    const double a = phi * M_PI / 180.0, rho = 0.05;
    const Vec3 x{0.5, rho * std::sin(a), -rho * std::cos(a)};
    EXPECT_NEAR(c.nearest(x).distance, R - rho, 1e-14) << phi;
  }
  // Above the rim plane: the nearest wall point is the rim line (y = +-R, z = 0).
  const Vec3 above{0.5, 0.07, 0.01};
  EXPECT_NEAR(c.nearest(above).distance, std::hypot(R - 0.07, 0.01), 1e-14);
  const Vec3 above_left{0.5, -0.06, 0.02};
  EXPECT_NEAR(c.nearest(above_left).distance, std::hypot(R - 0.06, 0.02), 1e-14);
  // Beyond the exit end (s > L) the nearest point is on the end circle.
  const Vec3 past{1.35, 0.0, -0.07};
  EXPECT_NEAR(c.nearest(past).distance, std::hypot(0.05, 0.005), 1e-14);
}

TEST(WallShapes, CylinderAlongATiltedAxis) {
  const Vec3 axis = core::normalized(Vec3{1.0, 0.0, -1.0});
  const geometry::Cylinder c{{0.0, 0.0, 0.0}, axis, 1.0, 0.2, false, {}};
  // A point at distance 0.05 from the axis, 0.5 along it.
  const Vec3 perp{0.0, 1.0, 0.0};
  const Vec3 x = axis * 0.5 + perp * 0.05;
  const auto sp = c.nearest(x);
  EXPECT_NEAR(sp.distance, 0.15, 1e-14);
  expect_vec_near(sp.normal, {0.0, -1.0, 0.0}, 1e-14);
}

TEST(WallShapes, VariantDispatchMatchesTheShape) {
  const geometry::WallShape w = geometry::Plane{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
  EXPECT_DOUBLE_EQ(geometry::nearest(w, {0.0, 0.0, 0.25}).distance, 0.25);
}

TEST(WallShapes, ASphereOnACylindersAxisIsARadiusAway) {
  // On the axis the radial direction is undefined (zero) or noise (1.7e-18 m off it): the
  // distance is the radius whatever the direction taken, and the normal is perpendicular to
  // the axis.
  const Vec3 axis = core::normalized(Vec3{1.0, 2.0, -0.5});
  const geometry::Cylinder full{{0.1, 0.0, 0.0}, axis, 0.5, 0.02, false, {}};
  for (const Vec3 off : {Vec3{}, Vec3{1.7e-18, 0.0, 0.0}, Vec3{0.0, -1.2e-17, 3e-18}}) {
    const geometry::SurfacePoint sp = full.nearest(full.origin + axis * 0.2 + off);
    EXPECT_NEAR(sp.distance, 0.02, 1e-15);
    EXPECT_NEAR(core::norm(sp.normal), 1.0, 1e-15);
    EXPECT_NEAR(core::dot(sp.normal, axis), 0.0, 1e-15);
  }
  // A half pipe's axis point is the radius above its bottom.
  const geometry::Cylinder half{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 0.5, 0.02, true, {0.0, 0.0, 1.0}};
  const geometry::SurfacePoint sp = half.nearest({0.2, 0.0, 0.0});
  EXPECT_NEAR(sp.distance, 0.02, 1e-15);
  expect_vec_near(sp.normal, {0.0, 0.0, 1.0}, 1e-15);
}
