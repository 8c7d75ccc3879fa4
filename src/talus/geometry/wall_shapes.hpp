#pragma once
// Wall shapes: the nearest point of the surface to a sphere centre. No physics here.
//
// Every shape answers nearest(x): the distance from x to the surface and the unit normal
// from the surface towards x. A plane is one-sided (a half-space: distance is signed, so a
// sphere that has passed through it is still pushed back); the bounded shapes are thin
// two-sided sheets, exact up to their edges, where the nearest point is on the edge.
// ChuteSurface (chute_surface.hpp) is the swept chute wall. Each of these is one primitive
// (0); a TriangleMesh (triangle_mesh.hpp) has one per facet, and a sphere may be near, and
// touch, several of them, each its own contact.

#include <algorithm>
#include <cstdint>
#include <span>
#include <type_traits>
#include <variant>

#include "talus/core/vec3.hpp"
#include "talus/geometry/chute_surface.hpp"
#include "talus/geometry/surface_point.hpp"
#include "talus/geometry/triangle_mesh.hpp"

namespace talus::geometry {

using core::Vec3;

// A unit vector perpendicular to the unit vector a.
inline Vec3 perpendicular(const Vec3& a) {
  // Crossed with the axis a is least along, so the cross product is far from zero.
  const double ax = std::fabs(a.x), ay = std::fabs(a.y), az = std::fabs(a.z);
  const Vec3 e = ax <= ay && ax <= az ? Vec3{1.0, 0.0, 0.0}
                 : ay <= az           ? Vec3{0.0, 1.0, 0.0}
                                      : Vec3{0.0, 0.0, 1.0};
  return core::normalized(core::cross(a, e));
}

// Infinite plane through `point` with unit `normal`; the solid side is behind the normal.
struct Plane {
  Vec3 point;
  Vec3 normal;

  SurfacePoint nearest(const Vec3& x) const { return {core::dot(x - point, normal), normal, 0}; }
  // nearest(x[q]) into out[q] for every q, member by member: GCC builds a whole SurfacePoint
  // on the stack and copies it in 16-byte loads from its 8-byte stores, which stall (one
  // instruction was an eighth of the wall loop's first pass in the paper's chute, whose pile
  // settles against two planes).
  void nearest_points(std::span<const Vec3> x, SurfacePoint* out) const {
    for (std::size_t q = 0; q < x.size(); ++q) {
      out[q].distance = core::dot(x[q] - point, normal);
      out[q].normal = normal;
      out[q].primitive = 0;
    }
  }
};

// Rectangle centred on `center`, spanned by the orthonormal in-plane axes u and v with
// half-extents half_u and half_v.
struct Rectangle {
  Vec3 center;
  Vec3 u;
  Vec3 v;
  double half_u = 0.0;
  double half_v = 0.0;

  Vec3 normal() const { return core::cross(u, v); }

  SurfacePoint nearest(const Vec3& x) const {
    const Vec3 d = x - center;
    const double a = std::clamp(core::dot(d, u), -half_u, half_u);
    const double b = std::clamp(core::dot(d, v), -half_v, half_v);
    return from_closest(x, center + u * a + v * b, normal());
  }
};

// The inside of a cylinder of `radius` around the axis from `origin` along unit `axis`,
// between s = 0 and s = length. With `half` set, only the half away from the unit direction
// `open` (perpendicular to the axis) is wall: a half pipe open towards `open`.
struct Cylinder {
  Vec3 origin;
  Vec3 axis;
  double length = 0.0;
  double radius = 0.0;
  bool half = false;
  Vec3 open;

  SurfacePoint nearest(const Vec3& x) const {
    // The squared distance to the point at (s, phi) separates into an axial and a radial
    // part, so clamping s to [0, L] and phi to the arc independently gives the exact nearest
    // point of the patch.
    const Vec3 d = x - origin;
    const double s_raw = core::dot(d, axis);
    const double s = std::clamp(s_raw, 0.0, length);
    const Vec3 radial = d - axis * s_raw;
    const double r = core::norm(radial);
    // On the axis, or within rounding of it, the radial direction is noise and every
    // direction is as near: take the bottom of a half pipe, or any perpendicular of the axis.
    Vec3 dir = r > 1e-12 * radius ? radial / r : half ? -open : perpendicular(axis);
    if (half && core::dot(dir, open) > 0.0) {
      // Beyond the rim: the nearest point is on the rim line on the same side.
      const Vec3 side = core::cross(axis, open);
      dir = core::dot(dir, side) >= 0.0 ? side : -side;
    }
    return from_closest(x, origin + axis * s + dir * radius, -dir);
  }
};

using WallShape = std::variant<Plane, Rectangle, Cylinder, ChuteSurface, TriangleMesh>;

// How many primitives the shape has: the key of a contact names one of them.
inline std::uint32_t primitive_count(const WallShape& shape) {
  if (const auto* mesh = std::get_if<TriangleMesh>(&shape)) return mesh->primitive_count();
  return 1;
}

// The nearest point of the whole surface (the nearest of a mesh's facets).
inline SurfacePoint nearest(const WallShape& shape, const Vec3& x) {
  return std::visit([&](const auto& s) { return s.nearest(x); }, shape);
}

// The nearest point of the shape's `primitive` (of the whole surface, for a shape of one).
inline SurfacePoint nearest(const WallShape& shape, const Vec3& x, std::uint32_t primitive) {
  if (const auto* mesh = std::get_if<TriangleMesh>(&shape)) return mesh->nearest(x, primitive);
  return nearest(shape, x);
}

// f(point) for every primitive of the shape nearer x than `reach`, in primitive order.
template <class F>
void for_each_primitive_near(const WallShape& shape, const Vec3& x, double reach, F&& f) {
  std::visit(
      [&](const auto& s) {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, TriangleMesh>) {
          s.for_each_near(x, reach, f);
        } else {
          const SurfacePoint sp = s.nearest(x);
          if (sp.distance < reach) f(sp);
        }
      },
      shape);
}

// nearest(shape, x[q], primitive[q]) into out[q] for every q: one dispatch on the shape for all
// of them, the chute's wall in a vector loop (ChuteSurface::nearest_points), a plane's without
// a copy. `primitive` is read only for a shape of several.
inline void nearest_points(const WallShape& shape, std::span<const Vec3> x,
                           const std::uint32_t* primitive, SurfacePoint* out) {
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, ChuteSurface> || std::is_same_v<S, Plane>) {
          s.nearest_points(x, out);
        } else if constexpr (std::is_same_v<S, TriangleMesh>) {
          for (std::size_t q = 0; q < x.size(); ++q) out[q] = s.nearest(x[q], primitive[q]);
        } else {
          for (std::size_t q = 0; q < x.size(); ++q) out[q] = s.nearest(x[q]);
        }
      },
      shape);
}

// How much the distance from a point to a wall can change when the point moves by d: a
// sphere found clear of the wall by a gap g is still clear while the bound stays below g,
// and the wall loop need not look at it again until then.
struct DistanceBound {
  enum class Kind : std::uint8_t {
    kNone,    // no bound (ChuteSurface on a curved base: its normal is corrected, within
              // O(d^2 / R_c), so its distance is not exact)
    kAny,     // |d|: an exact (Euclidean) distance changes no faster than the point moves
    kNormal,  // |d . normal|: a plane's signed distance changes only along its normal
    kAcross,  // |(0, d_y, d_z)|: a straight chute's distance between its ends (0 <= x <=
              // length) is that of the cross-section, in (y, z), and beyond them more
  };
  Kind kind = Kind::kNone;
  Vec3 normal;          // kNormal
  double length = 0.0;  // kAcross

  // Whether the bound holds for moves from x: kAcross only from between the ends, where the
  // distance is the cross-section's (a bead sliding down the chute is then not looked at
  // again for moving along it).
  bool holds_from(const Vec3& x) const {
    if (kind == Kind::kAcross) return x.x >= 0.0 && x.x <= length;
    return kind != Kind::kNone;
  }
  // The bound's square for a move by d, for a kind known at compile time (in the wall loop)
  // and for this one.
  template <Kind K>
  static double squared(const Vec3& d, const Vec3& normal) {
    if constexpr (K == Kind::kNormal) {
      const double along = core::dot(d, normal);
      return along * along;
    } else if constexpr (K == Kind::kAcross) {
      return d.y * d.y + d.z * d.z;
    } else {
      return core::norm2(d);
    }
  }
  double squared(const Vec3& d) const {
    switch (kind) {
      case Kind::kNormal:
        return squared<Kind::kNormal>(d, normal);
      case Kind::kAcross:
        return squared<Kind::kAcross>(d, normal);
      default:
        return squared<Kind::kAny>(d, normal);
    }
  }
};

inline DistanceBound distance_bound(const WallShape& shape) {
  using Kind = DistanceBound::Kind;
  if (const auto* c = std::get_if<ChuteSurface>(&shape))
    return c->base->is_straight() ? DistanceBound{Kind::kAcross, {}, c->length} : DistanceBound{};
  if (const auto* plane = std::get_if<Plane>(&shape)) return {Kind::kNormal, plane->normal, 0.0};
  return {Kind::kAny, {}, 0.0};
}

}  // namespace talus::geometry
