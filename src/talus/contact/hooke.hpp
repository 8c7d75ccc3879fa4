#pragma once
// The linear spring-dashpot with tangential history (Silbert et al. 2001, Phys. Rev. E 64,
// 051302; LAMMPS `pair gran/hooke/history`), [[contacts]] model = "hooke": normal stiffness
// k_n and tangential stiffness k_t given directly (N/m), damping from the restitution, so that
// e is exact at any impact speed, a tangential spring truncated at the Coulomb limit, and the
// same rolling resistance as Hertz-Mindlin.

#include <cmath>
#include <string_view>

#include "talus/contact/assemble.hpp"
#include "talus/contact/kinematics.hpp"
#include "talus/contact/normal.hpp"
#include "talus/contact/tangential.hpp"
#include "talus/core/constants.hpp"

namespace talus::contact {

struct Hooke {
  static constexpr std::string_view kName = "hooke";

  // Doubles only, as HertzMindlin::Params.
  struct Params {
    double stiffness = 0.0;             // k_n, N/m
    double tangential_stiffness = 0.0;  // k_t, N/m
    double damping_ratio = 0.0;         // zeta, from the restitution (linear_damping_ratio)
    double friction = 0.0;
    double rolling_friction = 0.0;
  };

  static Params make(double stiffness, double tangential_stiffness, double restitution,
                     double friction, double rolling_friction) {
    return {stiffness, tangential_stiffness, linear_damping_ratio(restitution), friction,
            rolling_friction};
  }

  static constexpr double touch_distance(double radius_sum) { return radius_sum; }
  static bool rolls(const Params& c) { return c.rolling_friction != 0.0; }

  // The damped oscillator's half period, the same at every speed:
  // t_c = pi / sqrt(k_n/m* - (c_n / 2m*)^2) = pi / (sqrt(k_n/m*) sqrt(1 - zeta^2)).
  static double contact_time(const Params& c, double m_eff, double /*r_eff*/, double /*v0*/) {
    return core::kPi /
           (std::sqrt(c.stiffness / m_eff) * std::sqrt(1.0 - c.damping_ratio * c.damping_ratio));
  }

  // The contact's force and torques; xi, the tangential spring, is updated in place. The
  // dashpots c = 2 zeta sqrt(m* k), normal and tangential (the latter while it sticks), have
  // the one damping ratio.
  // Always inlined: the force loops run it over vector lanes, which a call would break.
  template <bool kRolling = true>
  [[gnu::always_inline]] static ContactForce force(const Params& c, const Kinematics& k, double dt,
                                                   Vec3& xi) {
    const double v_n = core::dot(k.v_rel, k.normal);
    const double c_n = 2.0 * c.damping_ratio * std::sqrt(c.stiffness * k.m_eff);
    const double f_n = linear_normal(c.stiffness, c_n, k.overlap, v_n);
    const double c_t = 2.0 * c.damping_ratio * std::sqrt(c.tangential_stiffness * k.m_eff);
    const Vec3 ft = coulomb_spring(c.tangential_stiffness, c_t, c.friction, k.normal,
                                   slip_velocity(k), f_n, dt, xi);
    return assemble<kRolling>(k, f_n, ft, c.rolling_friction);
  }
};

}  // namespace talus::contact
