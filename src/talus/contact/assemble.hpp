#pragma once
// The last step every contact model shares: its normal and tangential forces and the rolling
// torque put together as the force and torques on the two spheres.

#include "talus/contact/kinematics.hpp"
#include "talus/contact/rolling.hpp"

namespace talus::contact {

// kRolling false: for coefficients known to have no rolling friction, whose rolling torque
// is zero; the same result without the work of finding it (a square root and a division).
template <bool kRolling>
[[gnu::always_inline]] inline ContactForce assemble(const Kinematics& k, double normal_force,
                                                    const Vec3& ft, double rolling_friction) {
  const Vec3& n = k.normal;
  ContactForce out;
  out.normal_force = normal_force;
  out.force = ft - n * normal_force;
  out.n_cross_ft = core::cross(n, ft);
  if constexpr (kRolling)
    out.rolling_torque = rolling_resistance(rolling_friction, n, k.w_rel, k.r_eff, normal_force);
  return out;
}

}  // namespace talus::contact
