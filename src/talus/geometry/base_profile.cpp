#include "talus/geometry/base_profile.hpp"

#include <algorithm>
#include <cmath>

namespace talus::geometry {

BaseProfile BaseProfile::straight() { return {}; }

BaseProfile BaseProfile::arc(double radius, bool concave, double length) {
  BaseProfile b;
  b.kind_ = concave ? "concave_arc" : "convex_arc";
  b.radius_ = radius;
  b.sign_ = concave ? 1.0 : -1.0;
  b.mid_ = 0.5 * length;
  b.offset_ = std::sqrt(radius * radius - b.mid_ * b.mid_);
  return b;
}

BaseProfile BaseProfile::polyline(std::vector<std::pair<double, double>> points) {
  BaseProfile b;
  b.kind_ = "polyline";
  b.points_ = std::move(points);
  return b;
}

double BaseProfile::curved_elevation(double s) const {
  if (radius_ > 0.0) {
    const double x = std::clamp(s - mid_, -radius_, radius_);
    // Zero at both ends; sign_ = +1 dips in the middle (concave).
    return sign_ * (offset_ - std::sqrt(radius_ * radius_ - x * x));
  }
  if (points_.empty()) return 0.0;
  if (s <= points_.front().first) return points_.front().second;
  for (std::size_t k = 1; k < points_.size(); ++k) {
    if (s <= points_[k].first) {
      const auto& [s0, b0] = points_[k - 1];
      const auto& [s1, b1] = points_[k];
      return b0 + (b1 - b0) * (s - s0) / (s1 - s0);
    }
  }
  return points_.back().second;
}

double BaseProfile::curved_slope(double s) const {
  if (radius_ > 0.0) {
    const double x = std::clamp(s - mid_, -0.999 * radius_, 0.999 * radius_);
    return sign_ * x / std::sqrt(radius_ * radius_ - x * x);
  }
  for (std::size_t k = 1; k < points_.size(); ++k) {
    if (s <= points_[k].first || k + 1 == points_.size()) {
      const auto& [s0, b0] = points_[k - 1];
      const auto& [s1, b1] = points_[k];
      return (b1 - b0) / (s1 - s0);
    }
  }
  return 0.0;
}

}  // namespace talus::geometry
