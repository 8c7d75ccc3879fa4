#pragma once
// Shared set-up for tests: the paper's Table 2 glass and small simulations built in code.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "talus/contact/pair_table.hpp"
#include "talus/engine/simulation.hpp"

namespace talus::test {

// A file's whole text ("" when it cannot be read).
inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// s with the first `from` replaced by `to`; a test failure when s lacks it.
inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

inline state::Material glass() { return {"glass", 2500.0, 5e6, 0.45}; }

// Materials a and b meet by Hertz-Mindlin with these properties.
inline void set_hertz(contact::PairTable& t, std::size_t a, std::size_t b, double restitution,
                      double friction, double rolling_friction = 0.0) {
  t.set(a, b,
        contact::HertzMindlin::mix(t.materials()[a], t.materials()[b], restitution, friction,
                                   rolling_friction));
}

// Materials a and b meet by the linear spring-dashpot, k_t = 2/7 k_n unless given.
inline void set_hooke(contact::PairTable& t, std::size_t a, std::size_t b, double stiffness,
                      double restitution, double friction, double rolling_friction = 0.0,
                      double tangential_stiffness = 0.0) {
  t.set(a, b,
        contact::Hooke::make(
            stiffness, tangential_stiffness > 0.0 ? tangential_stiffness : 2.0 / 7.0 * stiffness,
            restitution, friction, rolling_friction));
}

// A table with one material (glass) and the given Hertz-Mindlin pair properties.
inline contact::PairTable glass_table(double restitution, double friction,
                                      double rolling_friction = 0.0) {
  contact::PairTable t({glass()});
  set_hertz(t, 0, 0, restitution, friction, rolling_friction);
  return t;
}

// The same glass meeting by the linear spring-dashpot of stiffness k_n.
inline contact::PairTable hooke_glass_table(double stiffness, double restitution, double friction,
                                            double rolling_friction = 0.0) {
  contact::PairTable t({glass()});
  set_hooke(t, 0, 0, stiffness, restitution, friction, rolling_friction);
  return t;
}

inline engine::Settings settings(double dt, core::Vec3 gravity, double skin) {
  engine::Settings s;
  s.time_step = dt;
  s.gravity = gravity;
  s.skin = skin;
  return s;
}

inline engine::Simulation make_sim(contact::PairTable table, std::vector<geometry::Wall> walls,
                                   double dt, core::Vec3 gravity = {}, double skin = 2e-4) {
  return engine::Simulation(std::move(table), std::move(walls), settings(dt, gravity, skin));
}

inline geometry::Wall floor_wall(double z = 0.0) {
  geometry::Wall w;
  w.shape = geometry::Plane{{0.0, 0.0, z}, {0.0, 0.0, 1.0}};
  return w;
}

// The six planes of the closed cube [0, side]^3, facing inwards.
inline std::vector<geometry::Wall> closed_box(double side) {
  std::vector<geometry::Wall> walls;
  for (int a = 0; a < 3; ++a) {
    for (double at : {0.0, side}) {
      core::Vec3 pt{}, nrm{};
      pt[a] = at;
      nrm[a] = at == 0.0 ? 1.0 : -1.0;
      geometry::Wall w;
      w.shape = geometry::Plane{pt, nrm};
      walls.push_back(w);
    }
  }
  return walls;
}

}  // namespace talus::test
