#pragma once
// The tangential part of the contact models: a spring xi with history, kept in the current
// tangent plane and truncated at the Coulomb limit mu |F_n|, damped only while it sticks
// (PHYSICS.md section 1; LIGGGHTS `tangential history`).

#include <cmath>

#include "talus/core/vec3.hpp"

namespace talus::contact {

using core::Vec3;

// F_t on i for a spring of stiffness k_t (N/m) and damping gamma_t (N s/m, >= 0), given the
// slip velocity of i's surface relative to j's at the contact; updates xi in place.
// Both outcomes are computed and one is selected, with no branch: the force loops apply the
// law to many contacts at once in vector registers, where a branch cannot be taken per lane.
// The selected result has the same bits as a branch would give.
[[gnu::always_inline]] inline Vec3 coulomb_spring(double k_t, double gamma_t, double friction,
                                                  const Vec3& n, const Vec3& slip_velocity,
                                                  double normal_force, double dt, Vec3& xi) {
  Vec3 spring = xi + slip_velocity * dt;
  spring -= n * core::dot(spring, n);
  const Vec3 elastic = spring * (-k_t);
  const double limit = friction * std::fabs(normal_force);
  const double ft2 = core::norm2(elastic);
  const bool slides = ft2 > limit * limit;
  // Sliding: F_t on the Coulomb limit, the spring shortened to match.
  const Vec3 sliding = elastic * (limit / std::sqrt(ft2));
  // Sticking: the spring plus damping.
  const Vec3 sticking = elastic - slip_velocity * gamma_t;
  const Vec3 slid_spring = sliding * (-1.0 / k_t);
  xi = {slides ? slid_spring.x : spring.x, slides ? slid_spring.y : spring.y,
        slides ? slid_spring.z : spring.z};
  return {slides ? sliding.x : sticking.x, slides ? sliding.y : sticking.y,
          slides ? sliding.z : sticking.z};
}

}  // namespace talus::contact
