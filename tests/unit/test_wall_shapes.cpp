// Distance and normal from each wall shape, against independent formulas.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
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
  geometry::nearest_points(p, x, nullptr, out.data());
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

namespace {

// The distance from x to segment [a, b].
double segment_distance(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp(core::dot(x - a, ab) / core::norm2(ab), 0.0, 1.0);
  return core::norm(x - (a + ab * t));
}

// The distance from x to triangle (a, b, c) another way: to its plane where x projects inside
// it (all three edge tests agree with the normal), else to the nearest of its three edges.
double triangle_distance(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = core::normalized(core::cross(b - a, c - a));
  const double h = core::dot(x - a, n);
  const Vec3 q = x - n * h;
  const bool inside = core::dot(core::cross(b - a, q - a), n) >= 0.0 &&
                      core::dot(core::cross(c - b, q - b), n) >= 0.0 &&
                      core::dot(core::cross(a - c, q - c), n) >= 0.0;
  if (inside) return std::fabs(h);
  return std::min(
      {segment_distance(x, a, b), segment_distance(x, b, c), segment_distance(x, c, a)});
}

}  // namespace

TEST(WallShapes, TriangleNearestPointOnFaceEdgeAndCorner) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const geometry::TriangleMesh mesh = geometry::TriangleMesh::make({{a, b, c}});
    for (int k = 0; k < 40; ++k) {
      const Vec3 x{2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng)};
      const geometry::SurfacePoint sp = mesh.nearest(x, 0);
      EXPECT_NEAR(sp.distance, triangle_distance(x, a, b, c), 1e-12) << t << " " << k;
      EXPECT_NEAR(core::norm(sp.normal), 1.0, 1e-12);
      // The nearest point x - d n is on the triangle: its distance to it is zero.
      EXPECT_NEAR(triangle_distance(x - sp.normal * sp.distance, a, b, c), 0.0, 1e-12);
    }
  }
  // The regions by hand: the unit right triangle in z = 0.
  const geometry::TriangleMesh m =
      geometry::TriangleMesh::make({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}});
  EXPECT_NEAR(m.nearest({0.2, 0.3, 0.5}, 0).distance, 0.5, 1e-15);             // face
  expect_vec_near(m.nearest({0.2, 0.3, -0.5}, 0).normal, {0, 0, -1}, 1e-15);   // face, below
  EXPECT_NEAR(m.nearest({0.5, -0.3, 0.4}, 0).distance, 0.5, 1e-15);            // edge y = 0
  EXPECT_NEAR(m.nearest({1.0, 1.0, 0.0}, 0).distance, std::sqrt(0.5), 1e-15);  // hypotenuse
  EXPECT_NEAR(m.nearest({-0.3, -0.4, 0.0}, 0).distance, 0.5, 1e-15);           // corner a
  EXPECT_NEAR(m.nearest({1.3, -0.4, 0.0}, 0).distance, 0.5, 1e-15);            // corner b
  const geometry::SurfacePoint on = m.nearest({0.2, 0.2, 0.0}, 0);             // on the face
  EXPECT_EQ(on.distance, 0.0);
  expect_vec_near(on.normal, {0, 0, 1}, 1e-15);
}

TEST(WallShapes, AMeshNamesEachFacetNearASphere) {
  // Two facets meeting at a right angle along the x axis (a V-groove) and one far away.
  const geometry::WallShape groove = geometry::TriangleMesh::make({
      {{-1, 0, 0}, {1, 0, 0}, {0, -1, 1}},
      {{-1, 0, 0}, {1, 0, 0}, {0, 1, 1}},
      {{5, 5, 5}, {6, 5, 5}, {5, 6, 5}},
  });
  EXPECT_EQ(geometry::primitive_count(groove), 3u);
  const double r = 0.1;
  const Vec3 x{0.0, 0.0, r * std::sqrt(2.0)};  // resting in the groove, touching both sides
  std::vector<geometry::SurfacePoint> near;
  geometry::for_each_primitive_near(groove, x, r * 1.01,
                                    [&](const geometry::SurfacePoint& sp) { near.push_back(sp); });
  ASSERT_EQ(near.size(), 2u);
  EXPECT_EQ(near[0].primitive, 0u);
  EXPECT_EQ(near[1].primitive, 1u);
  for (const auto& sp : near) EXPECT_NEAR(sp.distance, r, 1e-15);
  expect_vec_near(near[0].normal, core::normalized(Vec3{0, 1, 1}), 1e-15);
  expect_vec_near(near[1].normal, core::normalized(Vec3{0, -1, 1}), 1e-15);
  // The whole surface's nearest point is one of the two; each facet's by its index.
  EXPECT_LT(geometry::nearest(groove, x).primitive, 2u);
  EXPECT_NEAR(geometry::nearest(groove, x).distance, r, 1e-15);
  const std::vector<Vec3> xs{x, x};
  const std::uint32_t prim[] = {1, 2};
  std::vector<geometry::SurfacePoint> out(2);
  geometry::nearest_points(groove, xs, prim, out.data());
  EXPECT_EQ(out[0].primitive, 1u);
  EXPECT_NEAR(out[1].distance, core::norm(Vec3{5, 5, 5} - x), 1e-12);
}
