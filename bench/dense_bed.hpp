#pragma once
// A dense bed of about 10,000 glass beads (2 mm and 3 mm, 30 % small by volume, the paper's
// Table 2 material) in a closed box, built on a slightly open lattice and settled under
// gravity, so that each bead has a few lasting contacts: the engine's dense workload.

#include <random>
#include <vector>

#include "talus/engine/simulation.hpp"

namespace talus::bench {

inline engine::Simulation dense_bed(int per_side = 16, int layers = 40, int settle_steps = 20000) {
  const double spacing = 0.00305, side = per_side * spacing;
  contact::PairTable table({state::Material{"glass", 2500.0, 5e6, 0.45}});
  table.set(0, 0,
            contact::HertzMindlin::mix(table.materials()[0], table.materials()[0], 0.9, 0.3, 0.0));
  std::vector<geometry::Wall> walls;
  auto add_plane = [&](core::Vec3 p, core::Vec3 n) {
    geometry::Wall w;
    w.shape = geometry::Plane{p, n};
    walls.push_back(w);
  };
  add_plane({0, 0, 0}, {0, 0, 1});
  add_plane({0, 0, 0}, {1, 0, 0});
  add_plane({side, 0, 0}, {-1, 0, 0});
  add_plane({0, 0, 0}, {0, 1, 0});
  add_plane({0, side, 0}, {0, -1, 0});
  engine::Simulation s(std::move(table), std::move(walls),
                       engine::Settings{.time_step = 1e-5,
                                        .gravity = {0, 0, -9.81},
                                        .skin = 0.0006,
                                        .max_overlap = 0.2,
                                        .box = {},
                                        .domain_lo = {},
                                        .domain_hi = {}});
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < per_side; ++j)
      for (int i = 0; i < per_side; ++i) {
        // 59 % of the beads small is 30 % of the volume: 0.3 / 0.7 * (3/2)^3 = 1.45 small per
        // large.
        const double r = u(rng) < 0.59 ? 0.001 : 0.0015;
        s.add_particle({0,
                        0,
                        r,
                        {(i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing},
                        {0.1 * (u(rng) - 0.5), 0.1 * (u(rng) - 0.5), 0.0},
                        {}});
      }
  for (int n = 0; n < settle_steps; ++n) s.step();
  return s;
}

}  // namespace talus::bench
