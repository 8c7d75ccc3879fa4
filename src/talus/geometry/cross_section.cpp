#include "talus/geometry/cross_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "talus/core/constants.hpp"

namespace talus::geometry {

namespace {

double deg(double a) { return a * core::kPi / 180.0; }

// sqrt(a^2 + b^2) without std::hypot's guard against overflow, which lengths in metres never
// need, and which makes hypot far slower than the square root it guards.
double length(double a, double b) { return std::sqrt(a * a + b * b); }

SectionPoint nearest_on_segment(const Point2& a, const Point2& b, double t, double n) {
  const double dt = b.t - a.t, dn = b.n - a.n;
  const double len2 = dt * dt + dn * dn;
  const double u = std::clamp(((t - a.t) * dt + (n - a.n) * dn) / len2, 0.0, 1.0);
  const Point2 q{a.t + u * dt, a.n + u * dn};
  const double len = std::sqrt(len2);
  return {q, {dt / len, dn / len}, length(t - q.t, n - q.n)};
}

}  // namespace

CrossSection CrossSection::semicircle(double radius) {
  CrossSection c("semicircle");
  c.radius_ = radius;
  c.depth_ = radius;
  return c;
}

CrossSection CrossSection::rectangle(double width, double height) {
  CrossSection c("rectangle");
  c.poly_ = {
      {-0.5 * width, height}, {-0.5 * width, 0.0}, {0.5 * width, 0.0}, {0.5 * width, height}};
  c.depth_ = height;
  c.bottom_ = c.poly_.size() / 2;
  return c;
}

CrossSection CrossSection::vee(double half_angle_deg, double height) {
  CrossSection c("v");
  const double w = height * std::tan(deg(half_angle_deg));
  c.poly_ = {{-w, height}, {0.0, 0.0}, {w, height}};
  c.depth_ = height;
  c.bottom_ = c.poly_.size() / 2;
  return c;
}

CrossSection CrossSection::trapezoid(double base_width, double half_angle_deg, double height) {
  CrossSection c("trapezoid");
  const double b = 0.5 * base_width, w = b + height * std::tan(deg(half_angle_deg));
  c.poly_ = {{-w, height}, {-b, 0.0}, {b, 0.0}, {w, height}};
  c.depth_ = height;
  c.bottom_ = c.poly_.size() / 2;
  return c;
}

CrossSection CrossSection::flat(double width) {
  CrossSection c("flat");
  c.poly_ = {{-0.5 * width, 0.0}, {0.5 * width, 0.0}};
  c.depth_ = std::numeric_limits<double>::infinity();
  c.flat_ = true;
  c.bottom_ = 1;
  return c;
}

CrossSection CrossSection::polyline(std::vector<Point2> points, std::string shape) {
  if (points.size() < 2) throw std::invalid_argument("a section needs two points at least");
  CrossSection c(std::move(shape));
  c.poly_ = std::move(points);
  c.depth_ = std::min(c.poly_.front().n, c.poly_.back().n);
  c.bottom_ = 0;
  c.monotone_ = true;
  for (std::size_t k = 0; k < c.poly_.size(); ++k) {
    if (c.poly_[k].n <= c.poly_[c.bottom_].n) c.bottom_ = k;
    if (k > 0 && c.poly_[k].t < c.poly_[k - 1].t) c.monotone_ = false;
  }
  return c;
}

double CrossSection::half_width(double h) const {
  h = std::clamp(h, 0.0, depth_);
  if (radius_ > 0.0)
    return std::sqrt(std::max(0.0, radius_ * radius_ - (radius_ - h) * (radius_ - h)));
  // Right half of the polyline: vertices from the bottom-right to the rim.
  const Point2* prev = nullptr;
  for (std::size_t k = bottom_; k < poly_.size(); ++k) {
    const Point2& p = poly_[k];
    if (prev && p.n >= h && p.n > prev->n)
      return prev->t + (p.t - prev->t) * (h - prev->n) / (p.n - prev->n);
    prev = &p;
  }
  return poly_.back().t;
}

double CrossSection::area_below(double h) const {
  h = std::clamp(h, 0.0, depth_);
  if (radius_ > 0.0) {
    // Circular segment of height h.
    const double r = radius_;
    return r * r * std::acos((r - h) / r) - (r - h) * std::sqrt(std::max(0.0, 2.0 * r * h - h * h));
  }
  // Polyline sections are piecewise linear in width: Simpson per slice is exact enough.
  const int n = 64;
  double a = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z0 = h * k / n, z1 = h * (k + 1) / n, zm = 0.5 * (z0 + z1);
    a += (z1 - z0) * (half_width(z0) + 4.0 * half_width(zm) + half_width(z1)) / 3.0;
  }
  return a;
}

std::size_t CrossSection::segment_at(double t) const {
  // The last vertex at or left of t (t rising along the line), as a segment index.
  const auto it = std::upper_bound(poly_.begin(), poly_.end(), t,
                                   [](double v, const Point2& p) { return v < p.t; });
  const auto k = static_cast<std::size_t>(it - poly_.begin());
  return std::clamp<std::size_t>(k == 0 ? 0 : k - 1, 0, poly_.size() - 2);
}

double CrossSection::polyline_wall_height(double t) const {
  // Periodic across t: the plane is under every t, also beyond the period a bead drifts to.
  if (flat_) return 0.0;
  if (monotone_ && poly_.size() > 8) {
    // A long line (a mesh's section) whose t rises from rim to rim: the segment under t by
    // bisection, and its neighbours where a vertical one shares the t.
    const std::size_t k = segment_at(t);
    double best = depth_;
    for (std::size_t j = k == 0 ? 0 : k - 1; j <= std::min(k + 1, poly_.size() - 2); ++j) {
      const Point2 &a = poly_[j], &b = poly_[j + 1];
      if (t < a.t || t > b.t) continue;
      best = std::min(best,
                      b.t > a.t ? a.n + (b.n - a.n) * (t - a.t) / (b.t - a.t) : std::min(a.n, b.n));
    }
    return best;
  }
  // The lowest wall point at this t among the polyline's segments.
  double best = depth_;
  for (std::size_t k = 0; k + 1 < poly_.size(); ++k) {
    const Point2 &a = poly_[k], &b = poly_[k + 1];
    const double lo = std::min(a.t, b.t), hi = std::max(a.t, b.t);
    if (t < lo || t > hi) continue;
    best =
        std::min(best, hi > lo ? a.n + (b.n - a.n) * (t - a.t) / (b.t - a.t) : std::min(a.n, b.n));
  }
  return best;
}

bool CrossSection::contains(double t, double n, double r) const {
  if (n < 0.0 || n > depth_ - r) return false;
  if (std::fabs(t) > half_width(n)) return false;
  return nearest(t, n).distance >= r;
}

SectionPoint CrossSection::polyline_nearest(double t, double n) const {
  if (flat_) return {{t, 0.0}, {1.0, 0.0}, std::fabs(n)};
  SectionPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (monotone_ && poly_.size() > 8) {
    // Outwards from the segment under t, each way until a segment's nearest end is farther
    // along t alone than the nearest point found: none beyond can be nearer.
    const std::size_t k = segment_at(t);
    for (std::size_t j = k + 1; j-- > 0;) {
      if (t - poly_[j + 1].t > best.distance) break;
      const SectionPoint s = nearest_on_segment(poly_[j], poly_[j + 1], t, n);
      if (s.distance < best.distance) best = s;
    }
    for (std::size_t j = k + 1; j + 1 < poly_.size(); ++j) {
      if (poly_[j].t - t > best.distance) break;
      const SectionPoint s = nearest_on_segment(poly_[j], poly_[j + 1], t, n);
      if (s.distance < best.distance) best = s;
    }
    return best;
  }
  for (std::size_t k = 0; k + 1 < poly_.size(); ++k) {
    const SectionPoint s = nearest_on_segment(poly_[k], poly_[k + 1], t, n);
    if (s.distance < best.distance) best = s;
  }
  return best;
}

std::vector<Point2> CrossSection::outline(int arc_segments) const {
  if (radius_ <= 0.0) return poly_;
  std::vector<Point2> out;
  for (int k = 0; k <= arc_segments; ++k) {
    const double a = core::kPi * (1.0 + static_cast<double>(k) / arc_segments);  // pi .. 2 pi
    out.push_back({radius_ * std::cos(a), radius_ + radius_ * std::sin(a)});
  }
  return out;
}

double CrossSection::perimeter() const {
  if (radius_ > 0.0) return core::kPi * radius_;
  double p = 0.0;
  for (std::size_t k = 0; k + 1 < poly_.size(); ++k)
    p += length(poly_[k + 1].t - poly_[k].t, poly_[k + 1].n - poly_[k].n);
  return p;
}

double CrossSection::perimeter_below(double h) const {
  if (flat_) return perimeter();
  if (radius_ > 0.0) return 2.0 * radius_ * std::acos(1.0 - std::clamp(h, 0.0, depth_) / radius_);
  double p = 0.0;
  for (std::size_t k = 0; k + 1 < poly_.size(); ++k) {
    const Point2 &a = poly_[k], &b = poly_[k + 1];
    const double lo = std::min(a.n, b.n), hi = std::max(a.n, b.n);
    const double len = length(b.t - a.t, b.n - a.n);
    if (h >= hi) {
      p += len;
    } else if (h > lo) {
      p += len * (h - lo) / (hi - lo);  // a straight segment: its length is linear in n
    }
  }
  return p;
}

Point2 CrossSection::at_arc_length(double u) const {
  if (radius_ > 0.0) {
    const double a = core::kPi + u / radius_;
    return {radius_ * std::cos(a), radius_ + radius_ * std::sin(a)};
  }
  for (std::size_t k = 0; k + 1 < poly_.size(); ++k) {
    const double len = length(poly_[k + 1].t - poly_[k].t, poly_[k + 1].n - poly_[k].n);
    if (u <= len || k + 2 == poly_.size()) {
      const double f = std::clamp(u / len, 0.0, 1.0);
      return {poly_[k].t + f * (poly_[k + 1].t - poly_[k].t),
              poly_[k].n + f * (poly_[k + 1].n - poly_[k].n)};
    }
    u -= len;
  }
  return poly_.back();
}

}  // namespace talus::geometry
