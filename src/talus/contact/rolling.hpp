#pragma once
// The rolling part of the contact models: a constant directional torque.

#include <cmath>

#include "talus/core/vec3.hpp"

namespace talus::contact {

using core::Vec3;

// Magnitude mu_r R* |F_n|, opposing the relative rolling angular velocity (the part of
// w_i - w_j perpendicular to n); zero without rolling friction or rolling (selected, not
// branched, as in coulomb_spring).
[[gnu::always_inline]] inline Vec3 rolling_resistance(double rolling_friction, const Vec3& n,
                                                      const Vec3& w_rel, double r_eff,
                                                      double normal_force) {
  const Vec3 w_roll = w_rel - n * core::dot(w_rel, n);
  const double mag = core::norm(w_roll);
  const bool rolls = rolling_friction > 0.0 && mag > 0.0;
  const Vec3 torque = w_roll * (-rolling_friction * r_eff * std::fabs(normal_force) / mag);
  return {rolls ? torque.x : 0.0, rolls ? torque.y : 0.0, rolls ? torque.z : 0.0};
}

}  // namespace talus::contact
