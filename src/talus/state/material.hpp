#pragma once
// Materials and pair contact properties as the user gives them (PHYSICS.md section 1).

#include <string>

namespace talus::state {

struct Material {
  std::string name;
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.0;   // dimensionless, in (-1, 0.5)
};

// Properties of a contact between two materials (particle-particle or particle-wall).
struct PairProperties {
  double restitution = 1.0;       // e, in (0, 1]
  double friction = 0.0;          // mu, sliding (Coulomb)
  double rolling_friction = 0.0;  // mu_r, constant directional torque
};

}  // namespace talus::state
