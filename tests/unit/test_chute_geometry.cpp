// Chute geometry: distance and normal to each cross-section and base profile, against
// independent formulas or a brute-force search over the surface.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "talus/core/constants.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/geometry/wall_shapes.hpp"

using namespace talus;
using core::Vec3;
using geometry::CrossSection;

namespace {

geometry::ChuteSurface surface(CrossSection c, geometry::BaseProfile b, double length) {
  return {std::make_shared<CrossSection>(c), std::make_shared<geometry::BaseProfile>(b), length};
}

// Brute force: the smallest distance from x to points sampled densely on the surface.
double brute_distance(const geometry::ChuteSurface& s, const Vec3& x, int ns = 2000,
                      int nu = 2000) {
  double best = 1e9;
  const double per = s.section->perimeter();
  for (int i = 0; i <= ns; ++i) {
    const double sv = std::clamp(x.x - 0.01 + 0.02 * i / ns, 0.0, s.length);
    for (int j = 0; j <= nu; ++j) {
      const auto q = s.section->at_arc_length(per * j / nu);
      const Vec3 p{sv, q.t, q.n + s.base->elevation(sv)};
      best = std::min(best, core::norm(x - p));
    }
  }
  return best;
}

}  // namespace

TEST(CrossSection, SemicircleMatchesTheCircle) {
  const auto c = CrossSection::semicircle(0.075);
  EXPECT_DOUBLE_EQ(c.depth(), 0.075);
  EXPECT_NEAR(c.half_width(0.075), 0.075, 1e-15);
  EXPECT_NEAR(c.half_width(0.03), std::sqrt(0.075 * 0.075 - 0.045 * 0.045), 1e-15);
  EXPECT_NEAR(c.wall_height(0.06), 0.075 - std::sqrt(0.075 * 0.075 - 0.06 * 0.06), 1e-15);
  EXPECT_NEAR(c.area_below(0.075), 0.5 * core::kPi * 0.075 * 0.075, 1e-15);
  // Segment of height 0.03: R^2 acos((R-h)/R) - (R-h) sqrt(2Rh - h^2) = 0.0025157 m^2.
  EXPECT_NEAR(c.area_below(0.03), 0.075 * 0.075 * std::acos(0.6) - 0.045 * 0.06, 1e-15);
  // Inside: distance to the wall is R - (distance from the axis).
  const auto sp = c.nearest(0.02, 0.03);
  EXPECT_NEAR(sp.distance, 0.075 - std::hypot(0.02, 0.045), 1e-15);
  EXPECT_NEAR(c.perimeter(), core::kPi * 0.075, 1e-15);
}

TEST(CrossSection, PolygonsAgainstHandValues) {
  const auto r = CrossSection::rectangle(0.1, 0.05);
  EXPECT_DOUBLE_EQ(r.half_width(0.02), 0.05);
  EXPECT_NEAR(r.area_below(0.02), 0.002, 1e-12);
  EXPECT_NEAR(r.nearest(0.04, 0.03).distance, 0.01, 1e-15);  // nearer the side than the base
  EXPECT_NEAR(r.nearest(0.0, 0.004).distance, 0.004, 1e-15);
  EXPECT_NEAR(r.perimeter(), 0.2, 1e-15);

  const auto v = CrossSection::vee(45.0, 0.05);
  EXPECT_NEAR(v.half_width(0.02), 0.02, 1e-15);
  EXPECT_NEAR(v.area_below(0.02), 0.0004, 1e-12);
  // Distance from (0, n) to the line n = |t|: n / sqrt(2).
  EXPECT_NEAR(v.nearest(0.0, 0.03).distance, 0.03 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(v.wall_height(0.01), 0.01, 1e-15);

  const auto t = CrossSection::trapezoid(0.04, 30.0, 0.05);
  const double w = 0.02 + 0.02 * std::tan(core::kPi / 6.0);
  EXPECT_NEAR(t.half_width(0.02), w, 1e-15);
  EXPECT_NEAR(t.area_below(0.02), 0.02 * (0.02 + w), 1e-12);  // trapezoid area: h (b + w)
  EXPECT_NEAR(t.nearest(0.0, 0.01).distance, 0.01, 1e-15);
}

TEST(CrossSection, ContainsKeepsSpheresClearOfTheWall) {
  const auto c = CrossSection::semicircle(0.05);
  EXPECT_TRUE(c.contains(0.0, 0.002, 0.001));
  EXPECT_FALSE(c.contains(0.0, 0.0005, 0.001));
  EXPECT_FALSE(c.contains(0.0499, 0.049, 0.001));
  EXPECT_FALSE(c.contains(0.0, 0.0495, 0.001));  // above the rim less a radius
}

TEST(ChuteSurface, StraightSemicircleIsTheHalfPipe) {
  const auto s = surface(CrossSection::semicircle(0.075), geometry::BaseProfile::straight(), 1.3);
  const geometry::Cylinder pipe{{0.0, 0.0, 0.075}, {1.0, 0.0, 0.0}, 1.3, 0.075, true,
                                {0.0, 0.0, 1.0}};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> us(-0.05, 1.35), ut(-0.08, 0.08), un(-0.01, 0.09);
  for (int k = 0; k < 500; ++k) {
    const Vec3 x{us(rng), ut(rng), un(rng)};
    const auto a = s.nearest(x), b = pipe.nearest(x);
    EXPECT_NEAR(a.distance, b.distance, 1e-12) << x.x << " " << x.y << " " << x.z;
    if (a.distance > 1e-9) {
      EXPECT_NEAR(a.normal.x, b.normal.x, 1e-9);
      EXPECT_NEAR(a.normal.y, b.normal.y, 1e-9);
      EXPECT_NEAR(a.normal.z, b.normal.z, 1e-9);
    }
  }
}

// The batch the wall loop asks for gives nearest()'s bits point by point: on the straight
// half pipe (its vector loop, with the points it hands back to nearest(): past either end,
// above the centre, on the axis, on the wall), and on the shapes it does not treat itself.
TEST(ChuteSurface, NearestPointsIsNearestForEveryPoint) {
  const double r = 0.075;
  const auto pipe = surface(CrossSection::semicircle(r), geometry::BaseProfile::straight(), 1.3);
  const auto arc =
      surface(CrossSection::semicircle(r), geometry::BaseProfile::arc(2.0, true, 1.3), 1.3);
  const auto vee = surface(CrossSection::vee(40.0, 0.08), geometry::BaseProfile::straight(), 1.3);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> us(-0.05, 1.35), ut(-0.08, 0.08), un(-0.01, 0.09);
  std::vector<Vec3> x;
  for (int k = 0; k < 300; ++k) x.push_back({us(rng), ut(rng), un(rng)});
  x.push_back({0.5, 0.0, r});      // on the axis
  x.push_back({0.5, 0.0, 0.0});    // on the wall
  x.push_back({0.0, 0.01, 0.01});  // at an end, exactly
  x.push_back({1.3, -0.01, 0.01});
  for (const auto* s : {&pipe, &arc, &vee}) {
    // Every count, so that the chunks end anywhere.
    for (std::size_t n :
         {std::size_t{1}, std::size_t{63}, std::size_t{64}, std::size_t{65}, x.size()}) {
      std::vector<geometry::SurfacePoint> out(n);
      geometry::nearest_points(*s, {x.data(), n}, nullptr, out.data());
      for (std::size_t q = 0; q < n; ++q) {
        const geometry::SurfacePoint want = s->nearest(x[q]);
        EXPECT_EQ(out[q].distance, want.distance) << q << " of " << n;
        EXPECT_TRUE(out[q].normal == want.normal) << q << " of " << n;
        EXPECT_EQ(out[q].primitive, want.primitive) << q << " of " << n;
      }
    }
  }
}

// What the wall loop's clearance test relies on: from a point where a wall's distance bound
// holds, no move changes the distance by more than the bound (a plane's, signed, by no more
// either way). Moves along the straight chute, past its ends too, and within a plane cost
// nothing. A curved base has no bound.
TEST(DistanceBound, NoMoveChangesTheDistanceByMore) {
  using Kind = geometry::DistanceBound::Kind;
  const auto pipe =
      surface(CrossSection::semicircle(0.075), geometry::BaseProfile::straight(), 1.3);
  const auto vee = surface(CrossSection::vee(40.0, 0.08), geometry::BaseProfile::straight(), 1.3);
  const auto arc =
      surface(CrossSection::semicircle(0.075), geometry::BaseProfile::arc(2.0, true, 1.3), 1.3);
  const geometry::Plane plane{{0.1, 0.2, 0.3}, core::normalized(Vec3{1.0, -2.0, 0.5})};
  const geometry::Rectangle gate{{0.3, 0.0, 0.04}, {0, 1, 0}, {0, 0, 1}, 0.08, 0.05};
  EXPECT_EQ(geometry::distance_bound(pipe).kind, Kind::kAcross);
  EXPECT_EQ(geometry::distance_bound(arc).kind, Kind::kNone);
  EXPECT_FALSE(geometry::distance_bound(arc).holds_from({0.5, 0.0, 0.01}));
  EXPECT_EQ(geometry::distance_bound(plane).kind, Kind::kNormal);
  EXPECT_EQ(geometry::distance_bound(gate).kind, Kind::kAny);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> us(-0.1, 1.4), ut(-0.09, 0.09), un(-0.01, 0.1),
      step(-0.02, 0.02), slide(-0.5, 0.5);
  int held = 0;
  for (const geometry::WallShape& shape : {geometry::WallShape{pipe}, geometry::WallShape{vee},
                                           geometry::WallShape{plane}, geometry::WallShape{gate}}) {
    const geometry::DistanceBound bound = geometry::distance_bound(shape);
    for (int k = 0; k < 20000; ++k) {
      const Vec3 from{us(rng), ut(rng), un(rng)};
      if (!bound.holds_from(from)) continue;
      ++held;
      // Small moves every way, and long slides along the chute and within the plane.
      Vec3 d{step(rng), step(rng), step(rng)};
      if (k % 2 == 0) d.x += slide(rng);
      if (k % 3 == 0) d += core::cross(plane.normal, Vec3{slide(rng), slide(rng), slide(rng)});
      const double before = geometry::nearest(shape, from).distance;
      const double after = geometry::nearest(shape, from + d).distance;
      const double most = std::sqrt(bound.squared(d));
      EXPECT_GE(after, before - most - 1e-15) << k;
      if (bound.kind == Kind::kNormal) {
        EXPECT_LE(after, before + most + 1e-15) << k;
      }
    }
  }
  // Past the chute's ends the distance is not the cross-section's, and the bound does not hold.
  EXPECT_FALSE(geometry::distance_bound(pipe).holds_from({-0.01, 0.0, 0.01}));
  EXPECT_FALSE(geometry::distance_bound(pipe).holds_from({1.31, 0.0, 0.01}));
  EXPECT_GT(held, 60000);
}

TEST(ChuteSurface, SlopedPolylineBaseIsExactForAPlane) {
  // A rectangle section on a base rising 0.1 m over 1 m: the base is the plane n = 0.1 s.
  const auto s = surface(CrossSection::rectangle(0.2, 0.1),
                         geometry::BaseProfile::polyline({{0.0, 0.0}, {1.0, 0.1}}), 1.0);
  const Vec3 x{0.5, 0.0, 0.05 + 0.004};                 // 4 mm above the base, vertically
  const double expect = 0.004 / std::sqrt(1.0 + 0.01);  // perpendicular distance to the plane
  EXPECT_NEAR(s.nearest(x).distance, expect, 1e-14);
  const Vec3 n = s.nearest(x).normal;
  EXPECT_NEAR(n.x, -0.1 / std::sqrt(1.01), 1e-12);
  EXPECT_NEAR(n.z, 1.0 / std::sqrt(1.01), 1e-12);
}

TEST(ChuteSurface, ArcBaseMatchesBruteForceNearTheWall) {
  // Concave arc of radius 2 m on a 1.3 m chute, semicircle of 0.075 m: for points within
  // a bead diameter of the wall the first-order correction is far below a micrometre.
  const auto s =
      surface(CrossSection::semicircle(0.075), geometry::BaseProfile::arc(2.0, true, 1.3), 1.3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> us(0.05, 1.25), ua(-1.4, 1.4), ud(0.0005, 0.003);
  for (int k = 0; k < 20; ++k) {
    const double sv = us(rng), a = ua(rng), d = ud(rng);
    // A point d inside the wall at angle a (from the bottom), at this s.
    const double rho = 0.075 - d;
    const Vec3 x{sv, rho * std::sin(a), 0.075 - rho * std::cos(a) + s.base->elevation(sv)};
    EXPECT_NEAR(s.nearest(x).distance, brute_distance(s, x, 400, 4000), 2e-6) << k;
  }
  // Convex arcs bulge above the straight line, concave dip below; both meet it at the ends.
  const auto convex = geometry::BaseProfile::arc(2.0, false, 1.3);
  EXPECT_NEAR(convex.elevation(0.0), 0.0, 1e-15);
  EXPECT_NEAR(convex.elevation(1.3), 0.0, 1e-15);
  EXPECT_GT(convex.elevation(0.65), 0.0);
  EXPECT_LT(s.base->elevation(0.65), 0.0);
  EXPECT_NEAR(s.base->elevation(0.65), std::sqrt(4.0 - 0.65 * 0.65) - 2.0, 1e-15);
}

TEST(Chute, GravityFrameAndPlaces) {
  geometry::ChuteSpec spec;
  spec.length = 1.3;
  spec.inclination_deg = 30.0;
  spec.section = std::make_shared<CrossSection>(CrossSection::semicircle(0.075));
  spec.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
  spec.gate = 0.3;
  const geometry::Chute chute(spec);
  // PHYSICS.md section 3: g (sin theta, 0, -cos theta).
  EXPECT_NEAR(chute.gravity().x, 9.81 * 0.5, 1e-12);
  EXPECT_NEAR(chute.gravity().z, -9.81 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_EQ(chute.walls().size(), 3u);
  EXPECT_EQ(chute.walls()[geometry::Chute::kGateWall].name, "gate");
  EXPECT_EQ(chute.classify({0.5, 0.0, 0.01}, 0.001), geometry::Place::kInside);
  EXPECT_EQ(chute.classify({1.31, 0.0, 0.01}, 0.001), geometry::Place::kPastExit);
  EXPECT_EQ(chute.classify({0.5, 0.0, -0.01}, 0.001), geometry::Place::kThroughWall);
  EXPECT_EQ(chute.classify({0.5, 0.09, 0.08}, 0.001), geometry::Place::kOverRim);
  EXPECT_EQ(chute.classify({-0.01, 0.0, 0.01}, 0.001), geometry::Place::kBehindUpperEnd);
  EXPECT_NEAR(chute.height_above_base({0.5, 0.0, 0.01}), 0.01, 1e-15);
}

// inside_margin is how far a centre may move and stay inside (the exit check skips beads with
// more margin than they can have moved). Against rays in 500 directions from random points:
// no point along a ray within the margin is outside (the bound holds), and some point at 1.25
// margins is (the bound is not loose: within the rims it is the exact distance).
TEST(Chute, InsideMarginIsHowFarACentreMayMoveAndStayInside) {
  const double r = 0.0015;
  std::vector<Vec3> dirs;
  const int nd = 500;
  for (int k = 0; k < nd; ++k) {  // a Fibonacci sphere
    const double z = 1.0 - 2.0 * (k + 0.5) / nd, rho = std::sqrt(1.0 - z * z);
    const double phi = k * core::kPi * (3.0 - std::sqrt(5.0));
    dirs.push_back({rho * std::cos(phi), rho * std::sin(phi), z});
  }
  for (const CrossSection& c :
       {CrossSection::semicircle(0.075), CrossSection::rectangle(0.1, 0.05),
        CrossSection::vee(30.0, 0.05), CrossSection::trapezoid(0.04, 20.0, 0.05)}) {
    SCOPED_TRACE(c.shape());
    geometry::ChuteSpec spec;
    spec.length = 0.2;
    spec.section = std::make_shared<CrossSection>(c);
    spec.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
    const geometry::Chute chute(spec);
    const double hw = c.half_width(c.depth());
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int positive = 0;
    for (int k = 0; k < 400; ++k) {
      const Vec3 x{-2 * r + (spec.length + 4 * r) * u(rng), (hw + 2 * r) * (2 * u(rng) - 1),
                   -2 * r + (c.depth() + 4 * r) * u(rng)};
      const double m = chute.inside_margin(x, r);
      if (m <= 0.0) continue;
      ++positive;
      ASSERT_EQ(chute.classify(x, r), geometry::Place::kInside);
      bool out_beyond = false;
      for (const Vec3& d : dirs) {
        for (int j = 1; j <= 8; ++j)
          ASSERT_EQ(chute.classify(x + d * (m * j / 8.0 * (1.0 - 1e-9)), r),
                    geometry::Place::kInside)
              << "at " << x.x << " " << x.y << " " << x.z << " margin " << m;
        out_beyond =
            out_beyond || chute.classify(x + d * (1.25 * m), r) != geometry::Place::kInside;
      }
      EXPECT_TRUE(out_beyond) << "margin " << m << " at " << x.x << " " << x.y << " " << x.z;
    }
    EXPECT_GT(positive, 100);
  }
  // On a curved base no bound is known: every bead is classified.
  geometry::ChuteSpec spec;
  spec.length = 1.0;
  spec.section = std::make_shared<CrossSection>(CrossSection::semicircle(0.075));
  spec.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::arc(2.0, true, 1.0));
  EXPECT_EQ(geometry::Chute(spec).inside_margin({0.5, 0.0, 0.03}, r), 0.0);
}
