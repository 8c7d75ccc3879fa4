#include "talus/integrate/velocity_verlet.hpp"

#include <bit>
#include <cstdint>

#include "talus/core/vector_clones.hpp"

namespace talus::integrate {

// The maximum is taken over the bits: doubles >= 0 are ordered as the signed 64-bit integers
// they read as (a NaN, its sign bit cleared, reads as beyond all of them and comes back a
// NaN), and an integer maximum vectorises where a double one, with its NaN rules, does not.
TALUS_VECTOR_CLONES double largest_norm2(std::span<const core::Vec3> v) {
  std::int64_t most = 0;
  for (const core::Vec3& u : v) {
    const std::int64_t b = std::bit_cast<std::int64_t>(core::norm2(u)) & INT64_MAX;
    most = b > most ? b : most;
  }
  return std::bit_cast<double>(most);
}

}  // namespace talus::integrate
