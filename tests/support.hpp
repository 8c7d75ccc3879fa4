#pragma once
// Shared set-up for tests: the paper's Table 2 glass and small simulations built in code.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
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

// A file of these bytes in the tests' temporary folder `folder`; its path.
inline std::string temp_file(const std::string& folder, const std::string& name,
                             const std::string& bytes) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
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

// The plane z = origin.z as a grid of nx x ny squares of side h from `origin`, two facets
// each, the diagonals alternating (4, 6 or 8 facets around a vertex); with `jitter` (m) the
// inner grid points are moved at random in the plane: facets of unequal shapes. Up to h / 5 no
// facet turns over (a vertex moves 0.28 h at most, half the 0.71 h to its opposite side); more
// may fold the sheet onto itself.
inline std::vector<geometry::Facet> facet_sheet(int nx, int ny, double h, core::Vec3 origin = {},
                                                double jitter = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<core::Vec3> p(static_cast<std::size_t>((nx + 1) * (ny + 1)));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const bool inner = i > 0 && j > 0 && i < nx && j < ny;
      p[j * (nx + 1) + i] =
          origin + core::Vec3{h * i + (inner ? u(rng) : 0.0), h * j + (inner ? u(rng) : 0.0), 0.0};
    }
  }
  std::vector<geometry::Facet> f;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const core::Vec3 a = p[j * (nx + 1) + i], b = p[j * (nx + 1) + i + 1];
      const core::Vec3 c = p[(j + 1) * (nx + 1) + i + 1], d = p[(j + 1) * (nx + 1) + i];
      if ((i + j) % 2 == 0) {
        f.push_back({a, b, c});
        f.push_back({a, c, d});
      } else {
        f.push_back({a, b, d});
        f.push_back({b, c, d});
      }
    }
  }
  return f;
}

}  // namespace talus::test
