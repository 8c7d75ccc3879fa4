#pragma once
// The shapes of the regions beads are inserted into and removed from: an axis-aligned box, a
// cylinder between two end points, or a stretch of a chute's section (in the chute frame:
// between two positions s along it and two heights n above its base).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>

#include "talus/core/constants.hpp"
#include "talus/core/vec3.hpp"
#include "talus/geometry/base_profile.hpp"
#include "talus/geometry/cross_section.hpp"

namespace talus::insert {

struct Shape {
  enum class Kind : std::uint8_t { kBox, kCylinder, kSection };
  Kind kind = Kind::kBox;
  core::Vec3 lo, hi;      // a box's corners; the bounding box of the others
  core::Vec3 start, end;  // a cylinder's axis, from the centre of one end to the other's
  double radius = 0.0;    // a cylinder's, m
  // A section's: from s = lo.x to s = hi.x, between heights n_lo and n_hi (at most the rim)
  // above the base, measured along n from the base's elevation at s.
  std::shared_ptr<const geometry::CrossSection> section;
  std::shared_ptr<const geometry::BaseProfile> base;
  double n_lo = 0.0, n_hi = 0.0;

  static Shape box(const core::Vec3& lo, const core::Vec3& hi) {
    Shape s;
    s.lo = lo;
    s.hi = hi;
    return s;
  }
  static Shape cylinder(const core::Vec3& start, const core::Vec3& end, double radius) {
    Shape s;
    s.kind = Kind::kCylinder;
    s.start = start;
    s.end = end;
    s.radius = radius;
    // Its bounding box: about each end, the radius times the sine of the axis' angle to the
    // coordinate axis.
    const core::Vec3 a = core::normalized(end - start);
    for (int i = 0; i < 3; ++i) {
      const double reach = radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      s.lo[i] = std::min(start[i], end[i]) - reach;
      s.hi[i] = std::max(start[i], end[i]) + reach;
    }
    return s;
  }

  static Shape chute_section(std::shared_ptr<const geometry::CrossSection> section,
                             std::shared_ptr<const geometry::BaseProfile> base, double s_lo,
                             double s_hi, double n_lo, double n_hi) {
    Shape s;
    s.kind = Kind::kSection;
    s.n_lo = n_lo;
    s.n_hi = n_hi;
    // The box: the section's widest half width below n_hi (sampled: a polyline's may narrow)
    // and the base's lowest and highest elevation over the stretch (sampled, then a margin
    // of the largest step between samples, which bounds a smooth profile's excursion).
    double w = 0.0, z_lo = HUGE_VAL, z_hi = -HUGE_VAL;
    constexpr int kSamples = 64;
    for (int k = 0; k <= kSamples; ++k) {
      w = std::max(w, section->half_width(n_lo + (n_hi - n_lo) * k / kSamples));
      const double z = base->elevation(s_lo + (s_hi - s_lo) * k / kSamples);
      z_lo = std::min(z_lo, z);
      z_hi = std::max(z_hi, z);
    }
    double step = 0.0;
    for (int k = 0; k < kSamples; ++k)
      step = std::max(step, std::fabs(base->elevation(s_lo + (s_hi - s_lo) * (k + 1) / kSamples) -
                                      base->elevation(s_lo + (s_hi - s_lo) * k / kSamples)));
    s.lo = {s_lo, -w, z_lo + n_lo - step};
    s.hi = {s_hi, w, z_hi + n_hi + step};
    s.section = std::move(section);
    s.base = std::move(base);
    return s;
  }

  double volume() const {
    if (kind == Kind::kBox) return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    // A section's stretch is the straight one sheared along n by the base: the same volume.
    if (kind == Kind::kSection)
      return (hi.x - lo.x) * (section->area_below(n_hi) - section->area_below(n_lo));
    return core::kPi * radius * radius * core::norm(end - start);
  }

  // Whether a sphere of radius r centred at x lies wholly inside (r = 0: its centre).
  bool holds(const core::Vec3& x, double r) const {
    if (kind == Kind::kBox) {
      for (int i = 0; i < 3; ++i) {
        if (x[i] - r < lo[i] || x[i] + r > hi[i]) return false;
      }
      return true;
    }
    if (kind == Kind::kSection) {
      if (x.x - r < lo.x || x.x + r > hi.x) return false;
      const double n = x.z - base->elevation(x.x);
      return n - r >= n_lo && n + r <= n_hi && section->contains(x.y, n, r);
    }
    const core::Vec3 axis = end - start;
    const double len = core::norm(axis);
    const double along = core::dot(x - start, axis) / len;
    if (along - r < 0.0 || along + r > len) return false;
    const double across2 = core::norm2(x - start) - along * along;
    const double room = radius - r;
    return room >= 0.0 && across2 <= room * room;
  }
};

}  // namespace talus::insert
