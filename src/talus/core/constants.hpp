#pragma once

#include <numbers>

namespace talus::core {

inline constexpr double kPi = std::numbers::pi;

// Volume and mass of a sphere of radius r and density rho.
constexpr double sphere_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
constexpr double sphere_mass(double r, double rho) { return rho * sphere_volume(r); }
// Moment of inertia of a solid sphere, 2/5 m R^2 (PHYSICS.md section 2).
constexpr double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }

}  // namespace talus::core
