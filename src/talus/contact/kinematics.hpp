#pragma once
// What a contact model is given about one contact, and what it gives back. Every model
// (contact/models.hpp) takes the same inputs and returns the same result, so the force loops
// serve them all.

#include "talus/core/vec3.hpp"

namespace talus::contact {

using core::Vec3;

// For a wall, j is the wall: infinite radius and mass, so r_eff = R_i, m_eff = m_i, and j's
// velocity is the wall's (zero for fixed walls).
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

// The velocity of i's surface relative to j's at the contact, in the tangent plane.
[[gnu::always_inline]] inline Vec3 slip_velocity(const Kinematics& k) {
  const Vec3 v_surface = k.v_rel + core::cross(k.w_lever, k.normal);
  return v_surface - k.normal * core::dot(v_surface, k.normal);
}

}  // namespace talus::contact
