#pragma once
// Normal parts of the contact models: the force along the line of centres, positive when it
// pushes the spheres apart. approach_speed = (v_i - v_j) . n, positive while they close.

#include <cmath>

#include "talus/core/constants.hpp"

namespace talus::contact {

inline constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;  // 2 sqrt(5/6)

// Hertz spring k_n = 4/3 Y* sqrt(R* delta) with viscoelastic damping gamma_n = -2 sqrt(5/6)
// beta sqrt(S_n m*), S_n = 2 Y* sqrt(R* delta) (PHYSICS.md section 1). sqrt_rd = sqrt(R* delta).
[[gnu::always_inline]] inline double hertz_normal(double youngs_eff, double beta, double overlap,
                                                  double sqrt_rd, double m_eff,
                                                  double approach_speed) {
  const double s_n = 2.0 * youngs_eff * sqrt_rd;
  const double k_n = (2.0 / 3.0) * s_n;
  const double gamma_n = -kTwoSqrtFiveSixths * beta * std::sqrt(s_n * m_eff);
  return k_n * overlap + gamma_n * approach_speed;
}

// Linear spring and dashpot, F_n = k_n delta + c_n v_n (Silbert et al. 2001; LAMMPS
// hooke/history). c_n = 2 zeta sqrt(m* k_n), zeta from the restitution (linear_damping_ratio).
[[gnu::always_inline]] inline double linear_normal(double k_n, double c_n, double overlap,
                                                   double approach_speed) {
  return k_n * overlap + c_n * approach_speed;
}

// The damping ratio zeta that gives a linear spring-dashpot the restitution e at any impact
// speed: e = exp(-pi zeta / sqrt(1 - zeta^2)), so zeta = -ln e / sqrt(pi^2 + ln^2 e).
inline double linear_damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return -l / std::sqrt(l * l + core::kPi * core::kPi);
}

}  // namespace talus::contact
