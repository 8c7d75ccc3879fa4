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

// One cell of a grid over the particles, for the Lacey index: the volume of one species in it,
// the volume of all, and how many particles.
struct MixCell {
  double species_volume = 0.0;
  double volume = 0.0;
  std::size_t count = 0;
};

// Lacey's mixing index (Lacey 1954) of a species over the occupied cells:
// M = (s0^2 - s^2) / (s0^2 - sr^2), with s^2 the variance of the species' volume fraction over
// the cells (weighted by their particle counts), s0^2 = p (1 - p) that of a complete separation
// (p the species' overall fraction) and sr^2 = s0^2 / n that of a random mix of the mean n
// particles a cell holds: 0 separated, 1 randomly mixed. No data when p is 0 or 1, or when the
// cells hold one particle each (no random mix can be told from a separation then).
inline double lacey_index(const std::vector<MixCell>& cells) {
  double species = 0.0, all = 0.0, particles = 0.0;
  std::size_t occupied = 0;
  for (const MixCell& c : cells) {
    if (c.count == 0) continue;
    species += c.species_volume;
    all += c.volume;
    particles += static_cast<double>(c.count);
    ++occupied;
  }
  if (occupied == 0 || !(all > 0.0)) return kNoData;
  const double p = species / all, s0 = p * (1.0 - p);
  const double n = particles / static_cast<double>(occupied);
  if (!(s0 > 0.0) || !(n > 1.0)) return kNoData;
  double s2 = 0.0;
  for (const MixCell& c : cells) {
    if (c.count == 0) continue;
    const double d = c.species_volume / c.volume - p;
    s2 += static_cast<double>(c.count) * d * d;
  }
  s2 /= particles;
  return (s0 - s2) / (s0 - s0 / n);
}

}  // namespace talus::measure

namespace talus::measure {

// Whether a series has levelled off: over the last `share` of its time span, the least-squares
// line through it changes by less than `tolerance` of its mean level there. A fit, not a band
// around the mean: a few hundred beads' kinetic energy fluctuates by more than 2 % from sample
// to sample while its level holds. `change` is that relative change (signed; no data with
// fewer than three samples in the window or a zero level).
struct Level {
  double change = kNoData;
  bool steady = false;
};
inline Level level_over_end(const std::vector<double>& time, const std::vector<double>& value,
                            double share = 0.2, double tolerance = 0.02) {
  Level out;
  if (time.size() < 3 || time.size() != value.size()) return out;
  const double from = time.back() - share * (time.back() - time.front());
  double n = 0.0, st = 0.0, sv = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (time[k] < from) continue;
    n += 1.0;
    st += time[k];
    sv += value[k];
  }
  if (n < 3.0) return out;
  const double tm = st / n, vm = sv / n;
  double stt = 0.0, stv = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (time[k] < from) continue;
    stt += (time[k] - tm) * (time[k] - tm);
    stv += (time[k] - tm) * (value[k] - vm);
  }
  if (!(stt > 0.0) || vm == 0.0) return out;
  out.change = stv / stt * (time.back() - from) / std::fabs(vm);
  out.steady = std::fabs(out.change) < tolerance;
  return out;
}

}  // namespace talus::measure
