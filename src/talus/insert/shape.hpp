#pragma once
// The shapes of the regions beads are inserted into and removed from: an axis-aligned box or
// a cylinder between two end points.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "talus/core/constants.hpp"
#include "talus/core/vec3.hpp"

namespace talus::insert {

struct Shape {
  enum class Kind : std::uint8_t { kBox, kCylinder };
  Kind kind = Kind::kBox;
  core::Vec3 lo, hi;      // a box's corners
  core::Vec3 start, end;  // a cylinder's axis, from the centre of one end to the other's
  double radius = 0.0;    // a cylinder's, m

  static Shape box(const core::Vec3& lo, const core::Vec3& hi) {
    Shape s;
    s.lo = lo;
    s.hi = hi;
    return s;
  }
  static Shape cylinder(const core::Vec3& start, const core::Vec3& end, double radius) {
    Shape s;
    s.kind = Kind::kCylinder;
    s.start = start;
    s.end = end;
    s.radius = radius;
    // Its bounding box: about each end, the radius times the sine of the axis' angle to the
    // coordinate axis.
    const core::Vec3 a = core::normalized(end - start);
    for (int i = 0; i < 3; ++i) {
      const double reach = radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      s.lo[i] = std::min(start[i], end[i]) - reach;
      s.hi[i] = std::max(start[i], end[i]) + reach;
    }
    return s;
  }

  double volume() const {
    if (kind == Kind::kBox) return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    return core::kPi * radius * radius * core::norm(end - start);
  }

  // Whether a sphere of radius r centred at x lies wholly inside (r = 0: its centre).
  bool holds(const core::Vec3& x, double r) const {
    if (kind == Kind::kBox) {
      for (int i = 0; i < 3; ++i) {
        if (x[i] - r < lo[i] || x[i] + r > hi[i]) return false;
      }
      return true;
    }
    const core::Vec3 axis = end - start;
    const double len = core::norm(axis);
    const double along = core::dot(x - start, axis) / len;
    if (along - r < 0.0 || along + r > len) return false;
    const double across2 = core::norm2(x - start) - along * along;
    const double room = radius - r;
    return room >= 0.0 && across2 <= room * room;
  }
};

}  // namespace talus::insert
