#include "talus/geometry/chute_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "talus/core/vector_clones.hpp"
#include "talus/geometry/wall_shapes.hpp"

namespace talus::geometry {

SurfacePoint ChuteSurface::nearest(const core::Vec3& x) const {
  const double s = periodic ? x.x : std::clamp(x.x, 0.0, length);
  if (s == x.x && base->is_straight() && section->circle_radius() > 0.0) {
    // Between the ends, on a straight base, a semicircle's distance is its 2D one.
    const CrossSection::Radial r = CrossSection::radial(section->circle_radius(), x.y, x.z);
    if (r.valid && r.distance > 0.0)
      return {r.distance, core::Vec3{0.0, r.normal.t, r.normal.n}, 0};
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

TALUS_VECTOR_CLONES
void ChuteSurface::nearest_points(std::span<const core::Vec3> x, SurfacePoint* out) const {
  const double radius = section->circle_radius();
  if (!base->is_straight() || radius <= 0.0) {
    for (std::size_t q = 0; q < x.size(); ++q) out[q] = nearest(x[q]);
    return;
  }
  // A chunk at a time: the radial figures for all of it in one vector loop, into arrays by
  // component; then each point takes them, or nearest() where they do not hold (past an end,
  // above the centre, on the wall).
  constexpr std::size_t kChunk = 64;
  double distance[kChunk], nt[kChunk], nn[kChunk];
  char off[kChunk];
  const double start = periodic ? -std::numeric_limits<double>::infinity() : 0.0;
  const double end = periodic ? std::numeric_limits<double>::infinity() : length;
  for (std::size_t q0 = 0; q0 < x.size(); q0 += kChunk) {
    const std::size_t m = std::min(kChunk, x.size() - q0);
    const core::Vec3* const at = x.data() + q0;
    for (std::size_t k = 0; k < m; ++k) {
      const CrossSection::Radial r = CrossSection::radial(radius, at[k].y, at[k].z);
      distance[k] = r.distance;
      nt[k] = r.normal.t;
      nn[k] = r.normal.n;
      off[k] = (!r.valid + !(r.distance > 0.0) + !(at[k].x >= start) + !(at[k].x <= end)) != 0;
    }
    for (std::size_t k = 0; k < m; ++k)
      out[q0 + k] = off[k] ? nearest(at[k]) : SurfacePoint{distance[k], {0.0, nt[k], nn[k]}, 0};
  }
}

}  // namespace talus::geometry
