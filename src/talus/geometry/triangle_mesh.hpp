#pragma once
// A wall made of triangular facets, each a primitive of its own (its index): a thin two-sided
// sheet per facet, exact up to its edges and corners.
//
// Every facet within reach of a sphere is a candidate, and every facet it touches gives a
// contact of its own, keyed by the facet. That is right where facets meet in a concave corner
// (a sphere in a V-groove is pushed by both sides); where they are coplanar or meet at a
// convex edge, a sphere over the shared edge would be pushed twice. Merging those contacts
// into one (Kremmer & Favier 2001; Hu et al. 2013) belongs with the mesh reader, and until it
// exists the case file offers no mesh wall.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "talus/geometry/surface_point.hpp"

namespace talus::geometry {

struct Facet {
  Vec3 a, b, c;
};

// The point of triangle (a, b, c) closest to x, by the Voronoi region of x: a corner, an
// edge or the face (Ericson, Real-Time Collision Detection, 2005, section 5.1.5). `face` tells
// the last: there the distance and normal are the plane's, exact, not from the difference of
// x and the point (which, for x on the face, is rounding noise).
struct TrianglePoint {
  Vec3 point;
  bool face = false;
};

inline TrianglePoint closest_on_triangle(const Vec3& x, const Vec3& a, const Vec3& b,
                                         const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ax = x - a;
  const double d1 = core::dot(ab, ax), d2 = core::dot(ac, ax);
  if (d1 <= 0.0 && d2 <= 0.0) return {a};
  const Vec3 bx = x - b;
  const double d3 = core::dot(ab, bx), d4 = core::dot(ac, bx);
  if (d3 >= 0.0 && d4 <= d3) return {b};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + ab * (d1 / (d1 - d3))};
  const Vec3 cx = x - c;
  const double d5 = core::dot(ab, cx), d6 = core::dot(ac, cx);
  if (d6 >= 0.0 && d5 <= d6) return {c};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + ac * (d2 / (d2 - d6))};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))};
  // Inside the face: its barycentric coordinates from the areas opposite b and c.
  const double inv = 1.0 / (va + vb + vc);
  return {a + ab * (vb * inv) + ac * (vc * inv), true};
}

struct TriangleMesh {
  std::shared_ptr<const std::vector<Facet>> facets;
  std::shared_ptr<const std::vector<Vec3>> normals;  // per facet, unit, (b - a) x (c - a)

  // Throws std::invalid_argument, naming the facet, on a facet with a coordinate that is not
  // finite or with no area (its normal undefined).
  static TriangleMesh make(std::vector<Facet> facets) {
    std::vector<Vec3> normals(facets.size());
    for (std::size_t k = 0; k < facets.size(); ++k) {
      const Facet& f = facets[k];
      const Vec3 n = core::cross(f.b - f.a, f.c - f.a);
      const double area2 = core::norm(n);
      if (!std::isfinite(area2) || !(area2 > 0.0))
        throw std::invalid_argument(
            "facet " + std::to_string(k) +
            (std::isfinite(area2) ? " has no area" : " has a coordinate that is not finite"));
      normals[k] = n / area2;
    }
    return {std::make_shared<const std::vector<Facet>>(std::move(facets)),
            std::make_shared<const std::vector<Vec3>>(std::move(normals))};
  }

  std::uint32_t primitive_count() const { return static_cast<std::uint32_t>(facets->size()); }

  SurfacePoint nearest(const Vec3& x, std::uint32_t facet) const {
    const Facet& f = (*facets)[facet];
    const Vec3& n = (*normals)[facet];
    const TrianglePoint cp = closest_on_triangle(x, f.a, f.b, f.c);
    const double h = core::dot(x - f.a, n);
    if (cp.face) return {std::fabs(h), h < 0.0 ? -n : n, facet};
    // Off the face, the normal's side for x on the edge or corner itself.
    return from_closest(x, cp.point, h < 0.0 ? -n : n, facet);
  }

  // The nearest facet's point (the first of those as near).
  SurfacePoint nearest(const Vec3& x) const {
    SurfacePoint best{std::numeric_limits<double>::infinity(), {}, 0};
    for (std::uint32_t k = 0; k < primitive_count(); ++k) {
      const SurfacePoint sp = nearest(x, k);
      if (sp.distance < best.distance) best = sp;
    }
    return best;
  }

  // f(point) for every facet nearer x than `reach`, in facet order.
  template <class F>
  void for_each_near(const Vec3& x, double reach, F&& f) const {
    for (std::uint32_t k = 0; k < primitive_count(); ++k) {
      const SurfacePoint sp = nearest(x, k);
      if (sp.distance < reach) f(sp);
    }
  }
};

}  // namespace talus::geometry
