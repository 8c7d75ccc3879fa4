#pragma once
// Single impacts, sphere-sphere and sphere-wall, run until the spheres separate.

#include <algorithm>

#include "support.hpp"

namespace talus::test {

struct ImpactResult {
  core::Vec3 v_before, v_after;  // of sphere 0 (the sphere hitting the wall, or the left one)
  core::Vec3 w_after;
  double rel_normal_after = 0.0;  // separation speed along the line of centres (or from the wall)
  double contact_time = 0.0;      // s
  double max_overlap = 0.0;       // m
  std::vector<double> spin_history;  // w_y of sphere 0 during the contact
};

// Head-on impact of two equal spheres of radius r closing at speed v0 along x, meeting by
// the table's pair 0-0.
inline ImpactResult sphere_sphere(const contact::PairTable& table, double v0, double r, double dt) {
  auto s = make_sim(table, {}, dt);
  const double gap = 1e-7;
  s.add_particle({0, 0, r, {-(r + gap), 0, 0}, {0.5 * v0, 0, 0}, {}});
  s.add_particle({0, 0, r, {r + gap, 0, 0}, {-0.5 * v0, 0, 0}, {}});
  ImpactResult out;
  out.v_before = {v0, 0, 0};
  bool touched = false;
  for (long step = 0; step < 10000000; ++step) {
    s.step();
    const auto& p = s.particles();
    const double overlap = 2.0 * r - (p.x[1].x - p.x[0].x);
    if (overlap > 0.0) {
      touched = true;
      out.contact_time += dt;
      out.max_overlap = std::max(out.max_overlap, overlap);
    } else if (touched) {
      out.rel_normal_after = s.velocity(1).x - s.velocity(0).x;
      break;
    }
  }
  return out;
}

// A sphere of radius r hitting a plane z = 0 with normal speed vn, tangential speed vt along x
// and spin w0 about y, meeting it by the table's pair 0-0; no gravity.
inline ImpactResult sphere_wall(const contact::PairTable& table, double vn, double vt, double r,
                                double dt, double w0 = 0.0) {
  std::vector<geometry::Wall> walls{floor_wall()};
  auto s = make_sim(table, walls, dt);
  s.add_particle({0, 0, r, {0, 0, r + 1e-7}, {vt, 0, -vn}, {0, w0, 0}});
  ImpactResult out;
  out.v_before = {vt, 0, -vn};
  bool touched = false;
  for (long step = 0; step < 10000000; ++step) {
    s.step();
    const auto& p = s.particles();
    const double overlap = r - p.x[0].z;
    if (overlap > 0.0) {
      touched = true;
      out.contact_time += dt;
      out.max_overlap = std::max(out.max_overlap, overlap);
      out.spin_history.push_back(s.angular_velocity(0).y);
    } else if (touched) {
      out.v_after = s.velocity(0);
      out.w_after = s.angular_velocity(0);
      out.rel_normal_after = out.v_after.z;
      break;
    }
  }
  return out;
}

// The same with glass meeting glass by Hertz-Mindlin with restitution e (and friction mu).
inline ImpactResult sphere_sphere(double e, double v0, double r, double dt) {
  return sphere_sphere(glass_table(e, 0.3), v0, r, dt);
}
inline ImpactResult sphere_wall(double e, double mu, double vn, double vt, double r, double dt,
                                double w0 = 0.0) {
  return sphere_wall(glass_table(e, mu), vn, vt, r, dt, w0);
}

}  // namespace talus::test
