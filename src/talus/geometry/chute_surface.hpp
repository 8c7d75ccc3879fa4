#pragma once
// The chute's wall as one analytic surface: a cross-section swept along s in [0, L] in the
// chute frame (x = s, y = t, z = n), raised by the base profile b(s).
//
// For a straight base the distance separates into the axial part and the section's own 2D
// nearest point, so it is exact (a semicircle stays a true circle). For a curved base the
// 2D nearest point at the sphere's s is corrected onto the surface's true normal
// (tangents (1, 0, b') and the section tangent): exact for a planar sloped base, and
// within O(d^2 / R_c) for an arc of radius R_c at distance d.
// Beyond the exit (s > L) the nearest point is on the lip. A periodic chute's surface has no
// ends: it runs on along s, where beads drift past the period between two wraps.

#include <memory>
#include <span>

#include "talus/core/vec3.hpp"
#include "talus/geometry/base_profile.hpp"
#include "talus/geometry/cross_section.hpp"

namespace talus::geometry {

struct SurfacePoint;

struct ChuteSurface {
  std::shared_ptr<const CrossSection> section;
  std::shared_ptr<const BaseProfile> base;
  double length = 0.0;
  bool periodic = false;

  SurfacePoint nearest(const core::Vec3& x) const;
  // nearest(x[q]) into out[q] for every q, the same bits, with the straight semicircle
  // between its ends (where nearly every bead in the paper's chute is) in one loop without
  // branches, which vectorises.
  void nearest_points(std::span<const core::Vec3> x, SurfacePoint* out) const;
};

}  // namespace talus::geometry
