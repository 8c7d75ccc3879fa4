#pragma once
// A wall's prescribed rigid motion: none, a steady translation, a steady rotation about an
// axis, or a sinusoidal oscillation along a direction, between a start and a stop time (before
// the start the wall is where the case puts it; after the stop it stays where it came to).
// The shape is given in its body frame, which is the world frame until the start: a sphere
// centre x is taken into the body frame (Pose::to_body), the nearest point found there, and
// the normal turned back.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "talus/core/rotation.hpp"
#include "talus/core/vec3.hpp"

namespace talus::geometry {

using core::Vec3;

// Where the wall is: a world point is rotation (body - pivot) + pivot + shift.
struct Pose {
  core::Rotation rotation;
  Vec3 pivot;
  Vec3 shift;

  Vec3 to_body(const Vec3& x) const { return rotation.undo(x - pivot - shift) + pivot; }
  Vec3 to_world(const Vec3& b) const { return rotation.apply(b - pivot) + pivot + shift; }
};

struct Motion {
  enum class Kind : std::uint8_t { kNone, kTranslate, kRotate, kOscillate };
  Kind kind = Kind::kNone;
  Vec3 velocity;                  // kTranslate, m/s
  Vec3 axis_point;                // kRotate: a point of the axis, m
  Vec3 axis{0.0, 0.0, 1.0};       // kRotate: unit; kOscillate: the unit direction
  double angular_velocity = 0.0;  // kRotate, rad/s, right-handed about the axis
  double amplitude = 0.0;         // kOscillate, m
  double frequency = 0.0;         // kOscillate, Hz
  double start = 0.0;             // s
  double stop = std::numeric_limits<double>::infinity();  // s

  bool moves() const { return kind != Kind::kNone; }
  // Whether the wall is moving at time t (start <= t < stop).
  bool moving_at(double t) const { return moves() && t >= start && t < stop; }

  // The time moved by t: 0 before the start, stop - start after the stop.
  double elapsed(double t) const { return std::clamp(t, start, stop) - start; }

  Pose pose(double t) const {
    Pose p;
    const double tau = elapsed(t);
    switch (kind) {
      case Kind::kTranslate:
        p.shift = velocity * tau;
        break;
      case Kind::kRotate:
        p.pivot = axis_point;
        p.rotation = core::Rotation::about(axis, angular_velocity * tau);
        break;
      case Kind::kOscillate:
        p.shift = axis * (amplitude * std::sin(2.0 * std::numbers::pi * frequency * tau));
        break;
      case Kind::kNone:
        break;
    }
    return p;
  }

  // The velocity of the wall's material point at world point x, time t.
  Vec3 velocity_at(const Vec3& x, double t) const {
    if (!moving_at(t)) return {};
    switch (kind) {
      case Kind::kTranslate:
        return velocity;
      case Kind::kRotate:
        return core::cross(axis * angular_velocity, x - axis_point);
      case Kind::kOscillate: {
        const double w = 2.0 * std::numbers::pi * frequency;
        return axis * (amplitude * w * std::cos(w * elapsed(t)));
      }
      case Kind::kNone:
        break;
    }
    return {};
  }
  // The wall's angular velocity at time t, rad/s.
  Vec3 spin_at(double t) const {
    return kind == Kind::kRotate && moving_at(t) ? axis * angular_velocity : Vec3{};
  }

  // How far, at most, a body-frame point's world image within `radius` of the pivot has
  // moved between times t0 and t1 (so how far a sphere's body-frame position can have moved
  // for the wall's motion alone): the change of shift, and for a turn by dtheta, 2 sin(dtheta/2)
  // of the radius.
  double moved_between(double t0, double t1, double radius) const {
    const Pose a = pose(t0), b = pose(t1);
    if (kind == Kind::kRotate) {
      const double turn = std::fabs(angular_velocity * (elapsed(t1) - elapsed(t0)));
      return 2.0 * std::sin(std::min(turn, std::numbers::pi) / 2.0) * radius;
    }
    return core::norm(b.shift - a.shift);
  }
};

}  // namespace talus::geometry
