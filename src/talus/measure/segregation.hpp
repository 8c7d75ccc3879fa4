#pragma once
// Segregation measures of PHYSICS.md section 5.

#include <cmath>
#include <limits>
#include <vector>

namespace talus::measure {

// "No data": an empty bin has no composition and nothing collected has no segregation. NaN,
// not zero, which would read as a bin of large beads only or as a perfect mix; CSV files
// write it as nan, tables as a dash, figures leave a gap.
inline constexpr double kNoData = std::numeric_limits<double>::quiet_NaN();

// Relative solid volume fraction of the small particles (paper Eq. 1):
// phi = N_1 V_1 / (N_1 V_1 + N_2 V_2); generally, the small species' share of the volume.
inline double small_fraction(double small_volume, double total_volume) {
  return total_volume > 0.0 ? small_volume / total_volume : kNoData;
}

// Segregation intensity (paper Eq. 2): S = sqrt(sum_i (phi_i - phi_bar)^2 / n), over the bins
// given (those that hold anything); no data for none.
inline double segregation_intensity(const std::vector<double>& phi, double phi_bar) {
  if (phi.empty()) return kNoData;
  double s = 0.0;
  for (double p : phi) s += (p - phi_bar) * (p - phi_bar);
  return std::sqrt(s / static_cast<double>(phi.size()));
}

}  // namespace talus::measure
