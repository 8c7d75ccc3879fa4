#pragma once
// Materials as the user gives them (PHYSICS.md section 1).

#include <string>

namespace talus::state {

struct Material {
  std::string name;
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.0;   // dimensionless, in (-1, 0.5)
};

}  // namespace talus::state
