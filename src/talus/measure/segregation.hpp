#pragma once
// Segregation measures of PHYSICS.md section 5.

#include <cmath>
#include <vector>

namespace talus::measure {

// Relative solid volume fraction of the small particles (paper Eq. 1):
// phi = N_1 V_1 / (N_1 V_1 + N_2 V_2); generally, the small species' share of the volume.
inline double small_fraction(double small_volume, double total_volume) {
  return total_volume > 0.0 ? small_volume / total_volume : 0.0;
}

// Segregation intensity (paper Eq. 2): S = sqrt(sum_i (phi_i - phi_bar)^2 / n).
inline double segregation_intensity(const std::vector<double>& phi, double phi_bar) {
  if (phi.empty()) return 0.0;
  double s = 0.0;
  for (double p : phi) s += (p - phi_bar) * (p - phi_bar);
  return std::sqrt(s / static_cast<double>(phi.size()));
}

}  // namespace talus::measure
