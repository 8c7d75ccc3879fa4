#pragma once
// Mixing rules and the material-level derived quantities of PHYSICS.md section 1.

#include <cmath>

#include "talus/core/constants.hpp"
#include "talus/state/material.hpp"

namespace talus::contact {

// 1/Y* = (1 - nu_i^2)/Y_i + (1 - nu_j^2)/Y_j
inline double effective_youngs(const state::Material& a, const state::Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// 1/G* = 2(2 - nu_i)(1 + nu_i)/Y_i + 2(2 - nu_j)(1 + nu_j)/Y_j
inline double effective_shear(const state::Material& a, const state::Material& b) {
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
}

// beta = ln(e) / sqrt(ln(e)^2 + pi^2); zero for e = 1 (no damping), negative otherwise.
inline double damping_beta(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + core::kPi * core::kPi);
}

// 1/R* = 1/R_i + 1/R_j, 1/m* = 1/m_i + 1/m_j (a wall is R_j, m_j = infinity).
constexpr double harmonic(double a, double b) { return a * b / (a + b); }

// Rayleigh time of a sphere: T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = Y/(2(1+nu)).
inline double rayleigh_time(double radius, const state::Material& m) {
  const double g = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return core::kPi * radius * std::sqrt(m.density / g) / (0.1631 * m.poisson_ratio + 0.8766);
}

// Hertz contact duration of an elastic impact at approach speed v0:
// t_c = 2.868 (m*^2 / (R* Y*^2 v0))^(1/5).
inline double hertz_contact_time(double m_eff, double r_eff, double y_eff, double v0) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * v0), 0.2);
}

// Maximum overlap of that impact: delta_max = (15 m* v0^2 / (16 Y* sqrt(R*)))^(2/5).
inline double hertz_max_overlap(double m_eff, double r_eff, double y_eff, double v0) {
  return std::pow(15.0 * m_eff * v0 * v0 / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
}

}  // namespace talus::contact
