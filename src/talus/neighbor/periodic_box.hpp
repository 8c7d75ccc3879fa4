#pragma once
// Periodic boundaries: along a periodic axis the box [lo, hi) repeats with period L = hi - lo.
// Positions are wrapped into the box at each neighbour rebuild; between rebuilds they drift
// freely, and each listed pair carries the image shift (a multiple of L per axis, one of 27)
// that brings its second particle next to its first.

#include <array>
#include <cmath>
#include <cstdint>

#include "talus/core/vec3.hpp"

namespace talus::neighbor {

// x taken into [lo, lo + period) along a periodic axis; x itself when period is 0 (not
// periodic).
inline double wrap_into(double x, double lo, double period) {
  return period > 0.0 ? x - period * std::floor((x - lo) / period) : x;
}

struct PeriodicBox {
  std::array<bool, 3> periodic{};  // per axis
  core::Vec3 lo, hi;

  bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
  double length(int a) const { return hi[a] - lo[a]; }

  // The position moved into the box along the periodic axes.
  core::Vec3 wrap(core::Vec3 x) const {
    for (int a = 0; a < 3; ++a) {
      if (periodic[a]) x[a] = wrap_into(x[a], lo[a], length(a));
    }
    return x;
  }

  // Image code of a shift of (sx, sy, sz) periods, each in {-1, 0, 1}; 13 is no shift.
  static std::uint8_t image_code(int sx, int sy, int sz) {
    return static_cast<std::uint8_t>((sx + 1) + 3 * (sy + 1) + 9 * (sz + 1));
  }
  // The 27 shift vectors, indexed by image code.
  std::array<core::Vec3, 27> shifts() const {
    std::array<core::Vec3, 27> s{};
    for (int c = 0; c < 27; ++c) {
      const int k[3] = {c % 3 - 1, (c / 3) % 3 - 1, c / 9 - 1};
      for (int a = 0; a < 3; ++a) s[c][a] = periodic[a] ? k[a] * length(a) : 0.0;
    }
    return s;
  }
};

inline constexpr std::uint8_t kNoShift = 13;

}  // namespace talus::neighbor
