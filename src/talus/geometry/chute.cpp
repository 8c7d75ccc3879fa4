#include "talus/geometry/chute.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "talus/core/constants.hpp"

namespace talus::geometry {

namespace {
double rad(double deg) { return deg * core::kPi / 180.0; }
}  // namespace

Chute::Chute(ChuteSpec spec) : spec_(std::move(spec)) {
  if (spec_.section) rim_half_width_ = spec_.section->half_width(spec_.section->depth());
}

core::Vec3 Chute::gravity() const {
  const double th = rad(spec_.inclination_deg);
  return {spec_.gravity * std::sin(th), 0.0, -spec_.gravity * std::cos(th)};
}

std::vector<Wall> Chute::walls() const {
  std::vector<Wall> w(spec_.periodic ? 1 : 2);
  if (spec_.mesh) {
    w[0].shape = *spec_.mesh;
    w[0].name = "chute";
  } else if (spec_.section->is_flat()) {
    w[0].shape = Plane{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}};
    w[0].name = "base";
  } else {
    w[0].shape = ChuteSurface{spec_.section, spec_.base, spec_.length, spec_.periodic};
    w[0].name = "chute";
  }
  w[0].material = spec_.material;
  if (spec_.periodic) return w;
  w[1].shape = Plane{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  w[1].material = spec_.material;
  w[1].name = "upper_end";
  if (spec_.gate > 0.0) {
    Wall g;
    g.shape = Plane{{spec_.gate, 0.0, 0.0}, {-1.0, 0.0, 0.0}};
    g.material = spec_.material;
    g.name = "gate";
    w.push_back(g);
  }
  return w;
}

double Chute::base_height(double s, double t) const {
  return spec_.base->elevation(s) + spec_.section->wall_height(t);
}

double Chute::height_above_base(const core::Vec3& x) const { return x.z - base_height(x.x, x.y); }

Place Chute::classify(const core::Vec3& x, double radius) const {
  // A periodic chute has no ends (its beads drift past s = 0 and L between two wraps); a flat
  // one no sides either.
  if (!spec_.periodic) {
    if (x.x > spec_.length) return Place::kPastExit;
    if (x.x < -radius) return Place::kBehindUpperEnd;
  }
  const CrossSection& c = *spec_.section;
  const double n = x.z - spec_.base->elevation(x.x);
  if (!c.is_flat() && std::fabs(x.y) > rim_half_width_ + radius)
    return n >= c.depth() ? Place::kOverRim : Place::kThroughWall;
  if (n < c.wall_height(x.y) - radius) return Place::kThroughWall;
  return Place::kInside;
}

double Chute::inside_margin(const core::Vec3& x, double radius) const {
  if (!spec_.base->is_straight() || classify(x, radius) != Place::kInside) return 0.0;
  const double n = x.z - spec_.base->elevation(x.x);
  if (spec_.section->is_flat()) return n + radius;
  if (std::fabs(x.y) > rim_half_width_) return 0.0;
  // Inside is the intersection of -r <= s <= L, |t| <= rim half width + r and
  // n >= wall height(t) - r; the distance to its outside is the least distance to the outside
  // of one of them. On a straight base the last one is a cylinder along s, and its outside lies
  // below the wall (rim to rim, and level beyond the rims) moved down by r: the distance to
  // it is the distance from (t, n + r) to the wall, as long as |t| is within the rims (else
  // the level part beyond a rim may be nearer than the wall).
  const double to_ends = spec_.periodic ? std::numeric_limits<double>::infinity()
                                        : std::min(x.x + radius, spec_.length - x.x);
  const double to_side = rim_half_width_ + radius - std::fabs(x.y);
  const double to_wall = spec_.section->nearest(x.y, n + radius).distance;
  return std::max(0.0, std::min({to_ends, to_side, to_wall}));
}

core::Vec3 Chute::world_s() const {
  const double th = rad(spec_.inclination_deg);
  return {std::cos(th), 0.0, -std::sin(th)};
}

core::Vec3 Chute::world_n() const {
  const double th = rad(spec_.inclination_deg);
  return {std::sin(th), 0.0, std::cos(th)};
}

}  // namespace talus::geometry
