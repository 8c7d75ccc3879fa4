#pragma once
// Four consecutive Vec3 of an array are twelve doubles in a row: three vectors of four lanes,
// x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3. The loops that stream over the particle arrays
// (the kicks, the drift, the state check) run on these as they lie in memory: a per-particle
// scalar is spread over its three lanes, and nothing is taken apart by component. Left to
// itself, the compiler takes each array apart into x, y and z vectors and puts it back
// together, and those shuffles, not the arithmetic, bound the loop. Four lanes, not eight:
// the wider shuffles cost more than they save where the vectors are 256 bits wide
// (bench/README.md has the measurements).
//
// The arithmetic is lane by lane what the Vec3 operators do, in the same order, so a loop on
// quads gives the same bits as the same loop on Vec3.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "talus/core/vec3.hpp"

namespace talus::core {

using Lanes = double __attribute__((vector_size(32)));
using LaneBits = std::int64_t __attribute__((vector_size(32)));
static_assert(sizeof(Vec3) == 3 * sizeof(double), "a Vec3 array must be a double array");

inline constexpr std::size_t kQuad = 4;  // Vec3 in a quad

// Four Vec3, in memory order.
struct Quad {
  Lanes part[3];
};

inline Lanes load_lanes(const double* a) {
  Lanes l;
  std::memcpy(&l, a, sizeof l);
  return l;
}
inline Lanes splat(double a) { return Lanes{a, a, a, a}; }

// A quad's bytes at a, part by part (a copy of all 96 bytes at once goes through the stack).
inline Quad load_quad(const Vec3* a) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(a);
  Quad q;
  for (int k = 0; k < 3; ++k) std::memcpy(&q.part[k], bytes + sizeof(Lanes) * k, sizeof(Lanes));
  return q;
}
inline void store_quad(Vec3* a, const Quad& q) {
  auto* bytes = reinterpret_cast<unsigned char*>(a);
  for (int k = 0; k < 3; ++k) std::memcpy(bytes + sizeof(Lanes) * k, &q.part[k], sizeof(Lanes));
}

// s0 s0 s0 s1 | s1 s1 s2 s2 | s2 s3 s3 s3: each of four scalars over its Vec3's lanes.
inline Quad spread(Lanes s) {
  return {{__builtin_shufflevector(s, s, 0, 0, 0, 1), __builtin_shufflevector(s, s, 1, 1, 2, 2),
           __builtin_shufflevector(s, s, 2, 3, 3, 3)}};
}

// One Vec3 four times: x y z x | y z x y | z x y z.
inline Quad repeat(const Vec3& c) {
  return {{Lanes{c.x, c.y, c.z, c.x}, Lanes{c.y, c.z, c.x, c.y}, Lanes{c.z, c.x, c.y, c.z}}};
}

inline Quad operator+(const Quad& a, const Quad& b) {
  return {{a.part[0] + b.part[0], a.part[1] + b.part[1], a.part[2] + b.part[2]}};
}
inline Quad operator-(const Quad& a, const Quad& b) {
  return {{a.part[0] - b.part[0], a.part[1] - b.part[1], a.part[2] - b.part[2]}};
}
inline Quad operator*(const Quad& a, const Quad& b) {
  return {{a.part[0] * b.part[0], a.part[1] * b.part[1], a.part[2] * b.part[2]}};
}

// The four Vec3 taken apart: lane k of x, y, z is the k-th Vec3's component (for what needs
// whole vectors, such as a norm).
struct QuadAxes {
  Lanes x, y, z;
};
inline QuadAxes axes(const Quad& q) {
  const Lanes &a = q.part[0], &b = q.part[1], &c = q.part[2];
  const Lanes ab_x = __builtin_shufflevector(a, b, 0, 3, 6, 6);  // x0 x1 x2 -
  const Lanes ab_y = __builtin_shufflevector(a, b, 1, 4, 7, 7);  // y0 y1 y2 -
  const Lanes ab_z = __builtin_shufflevector(a, b, 2, 5, 5, 5);  // z0 z1 - -
  return {__builtin_shufflevector(ab_x, c, 0, 1, 2, 5),
          __builtin_shufflevector(ab_y, c, 0, 1, 2, 6),
          __builtin_shufflevector(ab_z, c, 0, 1, 4, 7)};
}

// Lane-wise integer maximum and minimum (no vector ?: in every compiler).
inline LaneBits max_bits(LaneBits a, LaneBits b) {
  const LaneBits m = a > b;
  return (a & m) | (b & ~m);
}
inline LaneBits min_bits(LaneBits a, LaneBits b) {
  const LaneBits m = a < b;
  return (a & m) | (b & ~m);
}

// The figures of many vectors u: the largest |u - centre|^2 and the bounding box (lo = hi = 0
// for none). A NaN component makes the largest square a NaN. (The largest |u| is at most
// |centre| more: the figures keep no |u|^2 of their own, whose norm and maximum would add a
// good part to the drift's pass.)
struct Spread {
  double spread2 = 0.0;
  Vec3 lo, hi;
};

// A Spread as it is gathered: in ordered bits, a double >= 0 as its bits (ordered as the signed
// integers they read as; a NaN, its sign cleared, reads as beyond all), and a component of
// either sign with the negative ones' order turned round. Integer minima and maxima vectorise
// where double ones, with their NaN rules, do not, and they are the same in any order: blocks
// of vectors on several threads join to the figures of all of them.
struct SpreadBits {
  std::int64_t spread = 0;
  std::int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX};
  std::int64_t hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};

  static std::int64_t square_bits(double s) { return std::bit_cast<std::int64_t>(s) & INT64_MAX; }
  static std::int64_t ordered(double d) {
    const auto b = std::bit_cast<std::int64_t>(d);
    return b ^ ((b >> 63) & INT64_MAX);
  }
  static double from_ordered(std::int64_t k) {
    return std::bit_cast<double>(k ^ ((k >> 63) & INT64_MAX));
  }
  // One vector u, of centre offset u - centre.
  void add(const Vec3& u, const Vec3& centre) {
    const std::int64_t k[3] = {ordered(u.x), ordered(u.y), ordered(u.z)};
    join(square_bits(norm2(u - centre)), k, k);
  }
  void join(std::int64_t spread2, const std::int64_t (&ulo)[3], const std::int64_t (&uhi)[3]) {
    spread = std::max(spread, spread2);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], ulo[a]);
      hi[a] = std::max(hi[a], uhi[a]);
    }
  }
  void join(const SpreadBits& o) { join(o.spread, o.lo, o.hi); }
  Spread figures() const {
    Spread s;
    s.spread2 = std::bit_cast<double>(spread);
    if (lo[0] <= hi[0]) {  // some vectors
      for (int a = 0; a < 3; ++a) {
        s.lo[a] = from_ordered(lo[a]);
        s.hi[a] = from_ordered(hi[a]);
      }
    }
    return s;
  }
};

// The same per lane, four vectors at a time, given as quads (always inlined, or the quads
// would go through memory to code compiled for no vector unit at all).
class SpreadLanes {
 public:
  explicit SpreadLanes(const Vec3& centre)
      : centre_(centre), cx_(splat(centre.x)), cy_(splat(centre.y)), cz_(splat(centre.z)) {}
  [[gnu::always_inline]] void add(const Quad& q) {
    const QuadAxes u = axes(q);
    const Lanes ox = u.x - cx_, oy = u.y - cy_, oz = u.z - cz_;
    spread_ = max_bits(spread_, square_bits(ox * ox + oy * oy + oz * oz));
    const LaneBits k[3] = {ordered(u.x), ordered(u.y), ordered(u.z)};
    for (int a = 0; a < 3; ++a) {
      lo_[a] = min_bits(lo_[a], k[a]);
      hi_[a] = max_bits(hi_[a], k[a]);
    }
  }
  void add(const Vec3& u) { tail_.add(u, centre_); }
  SpreadBits bits() const {
    SpreadBits b = tail_;
    for (int l = 0; l < 4; ++l)
      b.join(spread_[l], {lo_[0][l], lo_[1][l], lo_[2][l]}, {hi_[0][l], hi_[1][l], hi_[2][l]});
    return b;
  }

 private:
  static LaneBits square_bits(Lanes s) { return std::bit_cast<LaneBits>(s) & INT64_MAX; }
  static LaneBits ordered(Lanes d) {
    const auto b = std::bit_cast<LaneBits>(d);
    return b ^ ((b >> 63) & INT64_MAX);
  }
  static constexpr LaneBits kNoneLo = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX};
  static constexpr LaneBits kNoneHi = {INT64_MIN, INT64_MIN, INT64_MIN, INT64_MIN};
  Vec3 centre_;
  Lanes cx_, cy_, cz_;
  LaneBits spread_ = {0, 0, 0, 0};
  LaneBits lo_[3] = {kNoneLo, kNoneLo, kNoneLo}, hi_[3] = {kNoneHi, kNoneHi, kNoneHi};
  SpreadBits tail_;
};

}  // namespace talus::core
