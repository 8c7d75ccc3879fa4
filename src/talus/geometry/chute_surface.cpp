#include "talus/geometry/chute_surface.hpp"

#include <algorithm>
#include <cmath>

#include "talus/geometry/wall_shapes.hpp"

namespace talus::geometry {

SurfacePoint ChuteSurface::nearest(const core::Vec3& x) const {
  const double s = std::clamp(x.x, 0.0, length);
  if (s == x.x && base->is_straight()) {
    // Between the ends, on a straight base, a semicircle's distance is its 2D one.
    double distance = 0.0;
    Point2 normal;
    if (section->circle_distance(x.y, x.z, distance, normal) && distance > 0.0)
      return {distance, core::Vec3{0.0, normal.t, normal.n}, 0};
  }
  const double b = base->elevation(s);
  const SectionPoint sp = section->nearest(x.y, x.z - b);
  const core::Vec3 q{s, sp.point.t, sp.point.n + b};
  const core::Vec3 d = x - q;
  if (s != x.x) {
    // Past an end: the nearest point is on the end edge.
    return from_closest(x, q, core::Vec3{x.x > length ? 1.0 : -1.0, 0.0, 0.0});
  }
  const double slope = base->slope(s);
  if (slope == 0.0) return from_closest(x, q, core::Vec3{0.0, -sp.tangent.n, sp.tangent.t});
  // Normal of the swept surface: (1, 0, b') x (0, c_t', c_n'), turned towards x.
  core::Vec3 nrm{-slope * sp.tangent.t, -sp.tangent.n, sp.tangent.t};
  nrm = core::normalized(nrm);
  double dist = core::dot(d, nrm);
  if (dist < 0.0) {
    nrm = -nrm;
    dist = -dist;
  }
  return {dist, nrm, 0};
}

}  // namespace talus::geometry
