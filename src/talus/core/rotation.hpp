#pragma once
// Rotations as 3 x 3 matrices: about a unit axis by an angle (Rodrigues' formula), applied to
// a vector and, transposed, undone.

#include <cmath>

#include "talus/core/vec3.hpp"

namespace talus::core {

struct Rotation {
  // The rows; the identity by default.
  Vec3 r0{1.0, 0.0, 0.0}, r1{0.0, 1.0, 0.0}, r2{0.0, 0.0, 1.0};

  // About the unit vector `axis` by `angle` radians, right-handed.
  static Rotation about(const Vec3& axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
    const double x = axis.x, y = axis.y, z = axis.z;
    return {{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
            {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
            {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
  }
  Vec3 apply(const Vec3& v) const { return {dot(r0, v), dot(r1, v), dot(r2, v)}; }
  // The inverse rotation of v.
  Vec3 undo(const Vec3& v) const { return r0 * v.x + r1 * v.y + r2 * v.z; }
};

}  // namespace talus::core
