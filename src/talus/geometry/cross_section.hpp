#pragma once
// The chute's cross-section: the wall's shape in the (t, n) plane (PHYSICS.md section 3),
// with its lowest point at (0, 0) and its rim at height depth(). A semicircle is kept exact
// (an arc, no facets); the other shapes are polylines from the left rim to the right rim.
// A flat section is the plane n = 0 of a periodic chute, periodic across t with period
// `width`: no side walls and no rim (its depth is infinite).

#include <cmath>
#include <string>
#include <vector>

namespace talus::geometry {

struct Point2 {
  double t = 0.0;
  double n = 0.0;
};

// Nearest point of the section's wall to (t, n), with its unit tangent there.
struct SectionPoint {
  Point2 point;
  Point2 tangent;
  double distance = 0.0;
};

class CrossSection {
 public:
  static CrossSection semicircle(double radius);
  static CrossSection rectangle(double width, double height);
  static CrossSection vee(double half_angle_deg, double height);
  static CrossSection trapezoid(double base_width, double half_angle_deg, double height);
  static CrossSection flat(double width);
  // A polyline from the left rim to the right rim (a mesh's section, mesh_section.hpp), its
  // lowest point at n = 0 and its rim the lower of its two ends. Widths and areas take its
  // right half (from its lowest vertex on) as the half width, so it should be symmetric about
  // t = 0. Throws std::invalid_argument for fewer than two points.
  static CrossSection polyline(std::vector<Point2> points, std::string shape);

  bool is_flat() const { return flat_; }

  const std::string& shape() const { return shape_; }
  double depth() const { return depth_; }  // from the lowest point to the rim, m
  // Half the width of the section at height h above its lowest point.
  double half_width(double h) const;
  // Area of the section below height h (the wetted area of a flow h deep), m^2.
  double area_below(double h) const;
  // Height of the wall above the lowest point at transverse position t (the local base).
  // (A semicircle answers inline: the exit check asks for every watched bead at every step.)
  double wall_height(double t) const {
    if (radius_ > 0.0) {
      const double tc = t < -radius_ ? -radius_ : (t > radius_ ? radius_ : t);
      return radius_ - std::sqrt(radius_ * radius_ - tc * tc);
    }
    return polyline_wall_height(t);
  }
  // Whether a sphere of radius r at (t, n) is inside the section, clear of the wall by r.
  bool contains(double t, double n, double r) const;

  SectionPoint nearest(double t, double n) const {
    if (radius_ > 0.0) {
      // Lower half of the circle of radius R about (0, R); above the centre the nearest point
      // is a rim point. (Inline: the chute's walls ask for every candidate at every step.)
      const double dn = n - radius_;
      const double rho = std::sqrt(t * t + dn * dn);
      double ct, cn;  // unit direction from the centre
      if (dn > 0.0 || rho == 0.0) {
        ct = t >= 0.0 ? 1.0 : -1.0;
        cn = 0.0;
      } else {
        ct = t / rho;
        cn = dn / rho;
      }
      const Point2 q{radius_ * ct, radius_ + radius_ * cn};
      const double qt = t - q.t, qn = n - q.n;
      return {q, {-cn, ct}, std::sqrt(qt * qt + qn * qn)};
    }
    return polyline_nearest(t, n);
  }
  // For a semicircle and (t, n) below its centre: the distance to the wall and the unit
  // normal from the wall towards (t, n), along the radius through (t, n): |R - rho| and the
  // radial direction, one square root and one division (the chute's wall asks for every
  // touching bead at every step). `valid` is false elsewhere (not a semicircle, above its
  // centre, or at it): nearest() answers there. No branch, so that a loop over many points
  // vectorises (ChuteSurface::nearest_points): the figures are computed whatever the point,
  // and hold only where valid.
  struct Radial {
    double distance = 0.0;
    Point2 normal;
    bool valid = false;
  };
  double circle_radius() const { return radius_; }  // 0 for a polyline
  static Radial radial(double radius, double t, double n) {
    const double dn = n - radius;
    const double rho = std::sqrt(t * t + dn * dn);
    const double out = (rho < radius ? -1.0 : 1.0) / rho;  // inside: towards the centre
    // The conditions counted, not chained with &&, whose short circuit is a branch.
    const int met = (radius > 0.0) + !(dn > 0.0) + (rho != 0.0);
    return {std::abs(radius - rho), {t * out, dn * out}, met == 3};
  }
  // Points along the wall from rim to rim, for drawing.
  std::vector<Point2> outline(int arc_segments = 48) const;
  // Length of the wall from rim to rim, m.
  double perimeter() const;
  // Length of the wall below height h (the wetted perimeter of a flow h deep), m.
  double perimeter_below(double h) const;
  // The point at arc length u from the left rim (for placing roughness spheres).
  Point2 at_arc_length(double u) const;

 private:
  double polyline_wall_height(double t) const;
  std::size_t segment_at(double t) const;
  SectionPoint polyline_nearest(double t, double n) const;
  explicit CrossSection(std::string shape) : shape_(std::move(shape)) {}
  std::string shape_;
  double radius_ = 0.0;       // semicircle only
  std::vector<Point2> poly_;  // polyline shapes: vertices from left rim to right rim
  std::size_t bottom_ = 0;    // the last of the lowest vertices: the right half starts there
  bool monotone_ = false;     // t never falls from rim to rim (a polyline's, for bisection)
  double depth_ = 0.0;
  bool flat_ = false;
};

}  // namespace talus::geometry
