#pragma once
// A wall made of triangular facets, each a primitive of its own (its index): a thin two-sided
// sheet per facet, exact up to its edges and corners.
//
// The mesh is built once (TriangleMesh::make): coincident corners merged into shared vertices,
// each facet's neighbour across each edge and the facets around each vertex found, bad facets
// refused, and the facets binned in a uniform grid, so that those near a sphere are found
// without looking at the others.
//
// Every facet within reach of a sphere is a candidate. Of the facets a sphere touches, only
// the genuine contacts push (genuine_contacts): where facets are coplanar or meet at a convex
// edge, a sphere over the shared edge or vertex is pushed once, not once per facet; in a
// concave corner each side pushes.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "talus/geometry/surface_point.hpp"

namespace talus::geometry {

struct Facet {
  Vec3 a, b, c;
};

// Which part of a triangle a nearest point lies on: the face, an edge (0: a-b, 1: b-c,
// 2: c-a) or a corner (0: a, 1: b, 2: c).
enum class Feature : std::uint8_t { kFace, kEdge0, kEdge1, kEdge2, kVertex0, kVertex1, kVertex2 };

// The point of triangle (a, b, c) closest to x, by the Voronoi region of x: a corner, an
// edge or the face (Ericson, Real-Time Collision Detection, 2005, section 5.1.5). On the face
// the distance and normal are the plane's, exact, not from the difference of x and the point
// (which, for x on the face, is rounding noise).
struct TrianglePoint {
  Vec3 point;
  Feature feature = Feature::kFace;
};

inline TrianglePoint closest_on_triangle(const Vec3& x, const Vec3& a, const Vec3& b,
                                         const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ax = x - a;
  const double d1 = core::dot(ab, ax), d2 = core::dot(ac, ax);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::kVertex0};
  const Vec3 bx = x - b;
  const double d3 = core::dot(ab, bx), d4 = core::dot(ac, bx);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::kVertex1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + ab * (d1 / (d1 - d3)), Feature::kEdge0};
  const Vec3 cx = x - c;
  const double d5 = core::dot(ab, cx), d6 = core::dot(ac, cx);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::kVertex2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + ac * (d2 / (d2 - d6)), Feature::kEdge2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::kEdge1};
  // Inside the face: its barycentric coordinates from the areas opposite b and c.
  const double inv = 1.0 / (va + vb + vc);
  return {a + ab * (vb * inv) + ac * (vc * inv), Feature::kFace};
}

// A mesh refused: the facet (counted from 0, in the order given) it is wrong at, and what is
// wrong with it; what() says "facet N (counted from 1) ...".
struct MeshError : std::invalid_argument {
  std::size_t facet;
  std::string detail;
  MeshError(std::size_t facet_index, const std::string& what_is_wrong)
      : std::invalid_argument("facet " + std::to_string(facet_index + 1) + " " + what_is_wrong),
        facet(facet_index),
        detail(what_is_wrong) {}
};

// What building a mesh mended, for a warning.
struct MeshRepairs {
  // Corners that were not bitwise equal but within the merge tolerance of a vertex, merged
  // into it (an exporter that wrote one vertex twice, rounded differently).
  std::size_t merged_corners = 0;
  double tolerance = 0.0;  // m: 1e-7 of the mesh's bounding-box diagonal
};

// The facets binned in a uniform grid of cubic cells, each facet in every cell its bounding
// box overlaps.
struct FacetGrid {
  Vec3 lo;                            // the grid's lowest corner
  double cell = 0.0;                  // m
  std::int64_t n[3] = {1, 1, 1};      // cells along each axis
  std::vector<std::uint32_t> first;   // per cell, into `facets`; one more at the end
  std::vector<std::uint32_t> facets;  // ascending within each cell
};

struct MeshData {
  std::vector<Facet> facets;
  std::vector<Vec3> normals;  // per facet, unit, (b - a) x (c - a)
  // Per facet, the in-plane vectors whose products with x - a are x's barycentric coordinates
  // u, v along b - a and c - a (of its foot on the plane): the face test in three products.
  std::vector<Vec3> dual_b, dual_c;
  std::vector<std::uint32_t> vertex;        // 3 per facet: its corners' vertex numbers
  std::vector<std::uint32_t> across;        // 3 per facet: the facet across edge 0, 1, 2, or kNone
  std::vector<std::uint32_t> around_first;  // per vertex, into `around`; one more at the end
  std::vector<std::uint32_t> around;        // the facets around each vertex, ascending
  std::size_t vertex_count = 0;
  Vec3 box_lo, box_hi;  // the bounding box
  FacetGrid grid;
};

struct TriangleMesh {
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  std::shared_ptr<const MeshData> data;

  // Builds the mesh of `facets` (in this order: facet k is primitive k). Throws
  // std::invalid_argument on no facets, and MeshError on a
  // facet with a coordinate that is not finite or with no area (also once its corners are
  // merged), on a facet that repeats another, and on an edge shared by more than two facets
  // (not a surface); an open surface (edges of one facet) is allowed.
  static TriangleMesh make(std::vector<Facet> facets, MeshRepairs* repairs = nullptr);

  std::uint32_t primitive_count() const { return static_cast<std::uint32_t>(data->facets.size()); }
  const std::vector<Facet>& facets() const { return data->facets; }

  // Whether x's foot on the facet's plane is well inside the face: a hair (1e-9 of the facet)
  // from its edges, where closest_on_triangle decides, as its neighbour's does.
  bool over_face(const Vec3& x, std::uint32_t facet) const {
    const Vec3 d = x - data->facets[facet].a;
    const double u = core::dot(d, data->dual_b[facet]), v = core::dot(d, data->dual_c[facet]);
    constexpr double kHair = 1e-9;
    return u > kHair && v > kHair && u + v < 1.0 - kHair;
  }
  SurfacePoint nearest(const Vec3& x, std::uint32_t facet) const {
    const Facet& f = data->facets[facet];
    const Vec3& n = data->normals[facet];
    const double h = core::dot(x - f.a, n);
    // Most spheres near a facet are over its face: the plane's distance, without the search
    // of the edges and corners.
    if (over_face(x, facet)) return {std::fabs(h), h < 0.0 ? -n : n, facet};
    const TrianglePoint cp = closest_on_triangle(x, f.a, f.b, f.c);
    if (cp.feature == Feature::kFace) return {std::fabs(h), h < 0.0 ? -n : n, facet};
    // Off the face, the normal's side for x on the edge or corner itself.
    return from_closest(x, cp.point, h < 0.0 ? -n : n, facet);
  }
  Feature feature(const Vec3& x, std::uint32_t facet) const {
    if (over_face(x, facet)) return Feature::kFace;
    const Facet& f = data->facets[facet];
    return closest_on_triangle(x, f.a, f.b, f.c).feature;
  }

  // The nearest facet's point (the lowest-numbered of those as near).
  SurfacePoint nearest(const Vec3& x) const;

  // f(point) for every facet nearer x than `reach`, in facet order: those in the grid's cells
  // within reach only.
  template <class F>
  void for_each_near(const Vec3& x, double reach, F&& f) const {
    std::vector<std::uint32_t>& near = facets_in_reach(x, reach);
    for (const std::uint32_t k : near) {
      // The facet's plane first: no nearer than it (most facets of a cell are off the plane).
      if (!(std::fabs(core::dot(x - data->facets[k].a, data->normals[k])) < reach)) continue;
      const SurfacePoint sp = nearest(x, k);
      if (sp.distance < reach) f(sp);
    }
  }

  // Of the facets a sphere centred at x touches (`facets`, ascending, with their distances),
  // which push it: keep[k] is set for those. A contact is genuine where its nearest point is a
  // local minimum of the distance over the whole surface: always on a face; on an edge only
  // where the facet across it (if any) has its nearest point on the same edge, a convex edge,
  // and then for the lower-numbered facet of the two; on a corner only where every facet
  // around the vertex has its nearest point there, and then for the lowest-numbered. Where x
  // is over the face of one facet, its edge and corner contacts with the neighbouring facets
  // are so not counted (Hu, Hu, Fang & Zhang 2013, Int. J. Numer. Meth. Eng.: a contact with an
  // edge or a vertex is invalid where an adjacent face is in contact); the local minimum also
  // drops the contacts with a facet two away across a thin one. With rounding, facets may
  // disagree about a shared edge or corner: if none is kept, the nearest is.
  void genuine_contacts(const Vec3& x, std::span<const std::uint32_t> facets,
                        std::span<const double> distance, std::span<char> keep) const;

 private:
  // The facets in the grid's cells that the box x +- reach overlaps, ascending, each once;
  // a scratch vector of the calling thread's.
  std::vector<std::uint32_t>& facets_in_reach(const Vec3& x, double reach) const;
};

}  // namespace talus::geometry
