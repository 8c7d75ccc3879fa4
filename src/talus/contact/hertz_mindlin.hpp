#pragma once
// Hertz-Mindlin contact with viscoelastic damping, a tangential spring with history truncated
// at the Coulomb limit, and optional constant directional rolling resistance
// (PHYSICS.md section 1; LIGGGHTS `model hertz tangential history`). The default model,
// [[contacts]] model = "hertz-mindlin": its stiffness comes from the materials' Young's
// moduli and Poisson ratios, its damping from the restitution.

#include <cmath>
#include <string_view>

#include "talus/contact/assemble.hpp"
#include "talus/contact/kinematics.hpp"
#include "talus/contact/mixing.hpp"
#include "talus/contact/normal.hpp"
#include "talus/contact/tangential.hpp"
#include "talus/state/material.hpp"

namespace talus::contact {

struct HertzMindlin {
  static constexpr std::string_view kName = "hertz-mindlin";

  // Mixed once per material pair (contact::PairTable). Doubles only: the force loops copy
  // them into vector lanes as they are.
  struct Params {
    double youngs_eff = 0.0;  // Y*, Pa
    double shear_eff = 0.0;   // G*, Pa
    double beta = 0.0;        // from the restitution, <= 0
    double friction = 0.0;
    double rolling_friction = 0.0;
  };

  static Params mix(const state::Material& a, const state::Material& b, double restitution,
                    double friction, double rolling_friction) {
    return {effective_youngs(a, b), effective_shear(a, b), damping_beta(restitution), friction,
            rolling_friction};
  }

  // The spheres touch, and the law applies, while closer than this.
  static constexpr double touch_distance(double radius_sum) { return radius_sum; }
  static bool rolls(const Params& c) { return c.rolling_friction != 0.0; }

  // Elastic Hertz contact duration at approach speed v0 (mixing.hpp).
  static double contact_time(const Params& c, double m_eff, double r_eff, double v0) {
    return hertz_contact_time(m_eff, r_eff, c.youngs_eff, v0);
  }

  // The contact's force and torques; xi, the tangential spring, is updated in place.
  // Mindlin tangential stiffness k_t = 8 G* sqrt(R* delta), damped with
  // gamma_t = -2 sqrt(5/6) beta sqrt(k_t m*) while it sticks.
  // Always inlined: the force loops run it over vector lanes, which a call would break.
  template <bool kRolling = true>
  [[gnu::always_inline]] static ContactForce force(const Params& c, const Kinematics& k, double dt,
                                                   Vec3& xi) {
    const double sqrt_rd = std::sqrt(k.r_eff * k.overlap);
    const double v_n = core::dot(k.v_rel, k.normal);
    const double f_n = hertz_normal(c.youngs_eff, c.beta, k.overlap, sqrt_rd, k.m_eff, v_n);
    const double k_t = 8.0 * c.shear_eff * sqrt_rd;
    const double gamma_t = -kTwoSqrtFiveSixths * c.beta * std::sqrt(k_t * k.m_eff);
    const Vec3 ft =
        coulomb_spring(k_t, gamma_t, c.friction, k.normal, slip_velocity(k), f_n, dt, xi);
    return assemble<kRolling>(k, f_n, ft, c.rolling_friction);
  }
};

// Elastic energy stored in a Hertz contact: U = (8/15) Y* sqrt(R*) delta^(5/2).
inline double hertz_energy(double youngs_eff, double r_eff, double overlap) {
  return 8.0 / 15.0 * youngs_eff * std::sqrt(r_eff) * std::pow(overlap, 2.5);
}

}  // namespace talus::contact
