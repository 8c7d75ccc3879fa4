#pragma once
// A chute built from a few parameters, in the chute frame of PHYSICS.md section 3: x = s
// down-slope from the closed upper end (s = 0) to the open exit (s = L), y = t transverse,
// z = n normal to the base, up. Gravity is tilted instead of the chute:
// g (sin theta, 0, -cos theta).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "talus/core/vec3.hpp"
#include "talus/geometry/base_profile.hpp"
#include "talus/geometry/cross_section.hpp"
#include "talus/geometry/wall.hpp"

namespace talus::geometry {

struct ChuteSpec {
  double length = 0.0;           // L, m
  double inclination_deg = 0.0;  // theta
  std::shared_ptr<const CrossSection> section;
  std::shared_ptr<const BaseProfile> base;
  double gate = 0.0;  // s of the gate, m; 0 for no gate
  std::uint16_t material = 0;
  double gravity = 9.81;  // m/s^2
  // Periodic along s with period `length` (and across t for a flat section): no upper end, no
  // gate, no exit; the base must be straight.
  bool periodic = false;
  // The chute's wall as a mesh in the chute frame, in place of the section swept along the
  // base (then `section` is the mesh's at the gate, for the fill, the bins and the monitors,
  // and the base is straight).
  std::optional<TriangleMesh> mesh;
};

// Where a particle is relative to the chute.
enum class Place { kInside, kPastExit, kThroughWall, kOverRim, kBehindUpperEnd };

class Chute {
 public:
  explicit Chute(ChuteSpec spec);

  const ChuteSpec& spec() const { return spec_; }
  core::Vec3 gravity() const;
  // Gravity normal to the base, of the same size: a periodic fill settles under it.
  core::Vec3 normal_gravity() const { return {0.0, 0.0, -spec_.gravity}; }
  // The chute wall, the closed upper end and (when gate > 0) the gate, in that order; a
  // periodic chute has its wall alone (a plane for a flat section).
  std::vector<Wall> walls() const;
  static constexpr std::size_t kGateWall = 2;

  // Height of the wall above the chute-frame origin line at (s, t): b(s) + section(t).
  double base_height(double s, double t) const;
  // Height above the local wall, along n, of a point.
  double height_above_base(const core::Vec3& x) const;
  Place classify(const core::Vec3& x, double radius) const;
  // How far the centre of a sphere at x may move, in any direction, and still be classified
  // kInside: a lower bound, 0 when x is not inside, and 0 wherever no cheap bound is known
  // (a curved base, or beside the section beyond its rim). The exit check classifies only
  // the spheres that may have gone that far.
  double inside_margin(const core::Vec3& x, double radius) const;

  // Unit vectors of the chute frame's s and n axes in the world (x horizontal, z up), for
  // ballistic flight after the exit.
  core::Vec3 world_s() const;
  core::Vec3 world_n() const;

 private:
  ChuteSpec spec_;
  double rim_half_width_ = 0.0;  // the section's half width at its rim (classify, per bead)
};

}  // namespace talus::geometry
