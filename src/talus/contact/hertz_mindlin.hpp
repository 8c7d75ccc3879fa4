#pragma once
// Hertz-Mindlin contact with viscoelastic damping, a tangential spring with history truncated
// at the Coulomb limit, and optional constant directional rolling resistance
// (PHYSICS.md section 1; LIGGGHTS `model hertz tangential history`).
//
// Each part is a pure function of explicit inputs; hertz_mindlin() composes them in the fixed
// order normal -> tangential -> rolling.

#include <cmath>

#include "talus/contact/pair_table.hpp"
#include "talus/core/vec3.hpp"

namespace talus::contact {

using core::Vec3;

// What the law needs to know about one contact. For a wall, j is the wall: infinite radius
// and mass, so r_eff = R_i, m_eff = m_i, and j's velocity is the wall's (zero for fixed walls).
struct Kinematics {
  double overlap = 0.0;  // delta_n > 0, m
  Vec3 normal;           // unit vector from i to j
  Vec3 v_rel;            // v_i - v_j at the centres, m/s
  Vec3 w_lever;          // R_i w_i + R_j w_j (wall: R_i w_i), m/s
  Vec3 w_rel;            // w_i - w_j (wall: w_i), rad/s
  double r_eff = 0.0;    // R*, m
  double m_eff = 0.0;    // m*, kg
};

struct ContactForce {
  Vec3 force;                 // on i (j gets -force)
  Vec3 n_cross_ft;            // n x F_t: the torque on i is R_i n x F_t, on j R_j n x F_t
  Vec3 rolling_torque;        // on i (j gets -rolling_torque)
  double normal_force = 0.0;  // F_n, elastic plus damping; may be slightly tensile
};

inline constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;  // 2 sqrt(5/6)

struct NormalResult {
  double force;  // F_n = k_n delta + gamma_n v_n, positive pushes the spheres apart
};

// Hertz spring k_n = 4/3 Y* sqrt(R* delta) with damping gamma_n = -2 sqrt(5/6) beta
// sqrt(S_n m*), S_n = 2 Y* sqrt(R* delta). approach_speed = (v_i - v_j) . n.
inline NormalResult hertz_normal(const contact::PairCoefficients& c, double overlap, double sqrt_rd,
                                 double m_eff, double approach_speed) {
  const double s_n = 2.0 * c.youngs_eff * sqrt_rd;
  const double k_n = (2.0 / 3.0) * s_n;
  const double gamma_n = -kTwoSqrtFiveSixths * c.beta * std::sqrt(s_n * m_eff);
  return {k_n * overlap + gamma_n * approach_speed};
}

// Mindlin tangential spring k_t = S_t = 8 G* sqrt(R* delta), kept in the current tangent
// plane and truncated at the Coulomb limit mu |F_n|; damping only while sticking.
// slip_velocity is the tangential velocity of i's surface relative to j's at the contact.
// Returns F_t on i and updates the spring xi in place.
// Both outcomes are computed and one is selected, with no branch: the pair loop applies the
// law to many contacts at once in vector registers, where a branch cannot be taken per lane.
// The selected result has the same bits as a branch would give.
inline Vec3 mindlin_tangential(const contact::PairCoefficients& c, double sqrt_rd, double m_eff,
                               const Vec3& n, const Vec3& slip_velocity, double normal_force,
                               double dt, Vec3& xi) {
  Vec3 spring = xi + slip_velocity * dt;
  spring -= n * core::dot(spring, n);
  const double k_t = 8.0 * c.shear_eff * sqrt_rd;
  const Vec3 elastic = spring * (-k_t);
  const double limit = c.friction * std::fabs(normal_force);
  const double ft2 = core::norm2(elastic);
  const bool slides = ft2 > limit * limit;
  // Sliding: F_t on the Coulomb limit, the spring shortened to match.
  const Vec3 sliding = elastic * (limit / std::sqrt(ft2));
  // Sticking: the spring plus damping.
  const double gamma_t = -kTwoSqrtFiveSixths * c.beta * std::sqrt(k_t * m_eff);
  const Vec3 sticking = elastic - slip_velocity * gamma_t;
  const Vec3 slid_spring = sliding * (-1.0 / k_t);
  xi = {slides ? slid_spring.x : spring.x, slides ? slid_spring.y : spring.y,
        slides ? slid_spring.z : spring.z};
  return {slides ? sliding.x : sticking.x, slides ? sliding.y : sticking.y,
          slides ? sliding.z : sticking.z};
}

// Constant directional torque of magnitude mu_r R* |F_n| opposing the relative rolling
// angular velocity (the part of w_i - w_j perpendicular to n); zero without rolling friction
// or rolling (selected, not branched, as above).
inline Vec3 rolling_resistance(const contact::PairCoefficients& c, const Vec3& n, const Vec3& w_rel,
                               double r_eff, double normal_force) {
  const Vec3 w_roll = w_rel - n * core::dot(w_rel, n);
  const double mag = core::norm(w_roll);
  const bool rolls = c.rolling_friction > 0.0 && mag > 0.0;
  const Vec3 torque = w_roll * (-c.rolling_friction * r_eff * std::fabs(normal_force) / mag);
  return {rolls ? torque.x : 0.0, rolls ? torque.y : 0.0, rolls ? torque.z : 0.0};
}

// kRolling false: for coefficients known to have no rolling friction, whose rolling torque is
// zero; the same result without the work of finding it (a square root and a division).
template <bool kRolling = true>
inline ContactForce hertz_mindlin(const contact::PairCoefficients& c, const Kinematics& k,
                                  double dt, Vec3& xi) {
  const Vec3& n = k.normal;
  const double sqrt_rd = std::sqrt(k.r_eff * k.overlap);
  const double v_n = core::dot(k.v_rel, n);
  const NormalResult normal = hertz_normal(c, k.overlap, sqrt_rd, k.m_eff, v_n);

  const Vec3 v_surface = k.v_rel + core::cross(k.w_lever, n);
  const Vec3 slip = v_surface - n * core::dot(v_surface, n);
  const Vec3 ft = mindlin_tangential(c, sqrt_rd, k.m_eff, n, slip, normal.force, dt, xi);

  ContactForce out;
  out.normal_force = normal.force;
  out.force = ft - n * normal.force;
  out.n_cross_ft = core::cross(n, ft);
  if constexpr (kRolling)
    out.rolling_torque = rolling_resistance(c, n, k.w_rel, k.r_eff, normal.force);
  return out;
}

// Elastic energy stored in a Hertz contact: U = (8/15) Y* sqrt(R*) delta^(5/2).
inline double hertz_energy(double youngs_eff, double r_eff, double overlap) {
  return 8.0 / 15.0 * youngs_eff * std::sqrt(r_eff) * std::pow(overlap, 2.5);
}

}  // namespace talus::contact
