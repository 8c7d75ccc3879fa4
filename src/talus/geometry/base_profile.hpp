#pragma once
// The chute base's elevation b(s) along the chute, relative to the straight line inclined at
// the chute's inclination (PHYSICS.md section 3). Straight: b = 0. A circular arc of radius Rc
// through both ends: concave (steeper at the top, flatter at the exit) dips below the line,
// convex bulges above it. A polyline: elevations at given s, linear in between.

#include <string>
#include <utility>
#include <vector>

namespace talus::geometry {

class BaseProfile {
 public:
  static BaseProfile straight();
  static BaseProfile arc(double radius, bool concave, double length);
  static BaseProfile polyline(std::vector<std::pair<double, double>> points);

  const std::string& kind() const { return kind_; }
  bool is_straight() const { return radius_ <= 0.0 && points_.empty(); }
  // A straight base answers inline: the wall's nearest point asks for every touching bead
  // at every step.
  double elevation(double s) const { return is_straight() ? 0.0 : curved_elevation(s); }
  double slope(double s) const {  // db/ds
    return is_straight() ? 0.0 : curved_slope(s);
  }

 private:
  double curved_elevation(double s) const;
  double curved_slope(double s) const;
  std::string kind_ = "straight";
  double radius_ = 0.0;
  double sign_ = 0.0;
  double mid_ = 0.0;
  double offset_ = 0.0;
  std::vector<std::pair<double, double>> points_;
};

}  // namespace talus::geometry
