#pragma once
// What a wall shape answers for a sphere centre x: the nearest point of one of its primitives
// (the whole surface of an analytic shape; one facet of a mesh).

#include <cstdint>

#include "talus/core/vec3.hpp"

namespace talus::geometry {

using core::Vec3;

struct SurfacePoint {
  double distance = 0.0;  // from the surface to x, m (signed for a plane)
  Vec3 normal;            // unit, from the surface towards x
  std::uint32_t primitive = 0;
};

// The surface point for x given its closest point cp; `fallback` is the normal used when x
// lies exactly on the surface.
inline SurfacePoint from_closest(const Vec3& x, const Vec3& cp, const Vec3& fallback,
                                 std::uint32_t primitive = 0) {
  const Vec3 diff = x - cp;
  const double dist = core::norm(diff);
  if (dist > 0.0) return {dist, diff / dist, primitive};
  return {0.0, fallback, primitive};
}

}  // namespace talus::geometry
