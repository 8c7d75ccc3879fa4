#pragma once
// A wall: a shape, the material its contacts use, its motion, and the time it is removed (a
// gate).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "talus/geometry/motion.hpp"
#include "talus/geometry/wall_shapes.hpp"

namespace talus::geometry {

struct Wall {
  WallShape shape;  // in its body frame (the world frame until its motion starts)
  Motion motion;
  std::uint16_t material = 0;
  double remove_time = std::numeric_limits<double>::infinity();  // s
  std::string name;
};

// The nearest point of the wall's `primitive` to x at time t, with the normal in the world
// frame: the shape's own for a wall that does not move.
inline SurfacePoint nearest_at(const Wall& w, const Vec3& x, std::uint32_t primitive, double t) {
  if (!w.motion.moves()) return nearest(w.shape, x, primitive);
  const Pose pose = w.motion.pose(t);
  SurfacePoint sp = nearest(w.shape, pose.to_body(x), primitive);
  sp.normal = pose.rotation.apply(sp.normal);
  return sp;
}

// The same for the whole surface (the nearest of a mesh's facets).
inline SurfacePoint nearest_at(const Wall& w, const Vec3& x, double t) {
  if (!w.motion.moves()) return nearest(w.shape, x);
  const Pose pose = w.motion.pose(t);
  SurfacePoint sp = nearest(w.shape, pose.to_body(x));
  sp.normal = pose.rotation.apply(sp.normal);
  return sp;
}

// The fastest its surface moves, m/s (for the time-step check's impact speed): a turning
// wall's at its point farthest from the axis, 0 for an unbounded plane or the chute's wall
// turning.
inline double fastest_speed(const Wall& w) {
  using Kind = Motion::Kind;
  const Motion& m = w.motion;
  if (m.kind == Kind::kTranslate) return core::norm(m.velocity);
  if (m.kind == Kind::kOscillate) return 2.0 * std::numbers::pi * m.frequency * m.amplitude;
  if (m.kind != Kind::kRotate) return 0.0;
  auto off_axis = [&m](const Vec3& x) {
    const Vec3 d = x - m.axis_point;
    return core::norm(d - m.axis * core::dot(d, m.axis));
  };
  double far = 0.0;
  if (const auto* mesh = std::get_if<TriangleMesh>(&w.shape)) {
    for (int k = 0; k < 8; ++k) {
      const Vec3& lo = mesh->data->box_lo;
      const Vec3& hi = mesh->data->box_hi;
      far =
          std::max(far, off_axis({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z}));
    }
  } else if (const auto* cyl = std::get_if<Cylinder>(&w.shape)) {
    far = std::max(off_axis(cyl->origin), off_axis(cyl->origin + cyl->axis * cyl->length)) +
          cyl->radius;
  } else if (const auto* rect = std::get_if<Rectangle>(&w.shape)) {
    far = off_axis(rect->center) + std::hypot(rect->half_u, rect->half_v);
  }
  return std::fabs(m.angular_velocity) * far;
}

}  // namespace talus::geometry
