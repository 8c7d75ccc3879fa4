// Coarse-grained fields (issue 21, item 2; PHYSICS.md section 8): mass and momentum spread
// over the grid add up to what the beads in the region carry, and a lattice at rest gives its
// exact packing and the hydrostatic normal stress of the weight above.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "support.hpp"
#include "talus/chute/chute_run.hpp"
#include "talus/config/case_file.hpp"
#include "talus/core/constants.hpp"
#include "talus/measure/coarse_grain.hpp"
#include "talus/output/fields_writer.hpp"

using namespace talus;

namespace {

using test::read_text;

output::FieldsSpec flat_spec(bool map, measure::KernelShape shape, double width) {
  output::FieldsSpec f;
  f.name = "test";
  f.map = map;
  f.kernel = {shape, width};
  f.spacing = 0.5 * width;
  f.s_lo = 0.0;
  f.s_hi = 0.03;
  f.s_period = 0.03;
  f.t_lo = -0.0075;
  f.t_hi = 0.0075;
  f.t_periodic = true;
  f.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
  f.labels = {"glass_2mm", "glass_3mm"};
  f.diameters = {0.002, 0.003};
  return f;
}

struct Totals {
  double mass = 0.0;
  core::Vec3 momentum;
};

Totals grid_totals(const output::FieldsWriter& w) {
  Totals t;
  for (const auto& n : w.nodes()) {
    t.mass += n.mass * w.node_volume();
    t.momentum += n.momentum * w.node_volume();
  }
  return t;
}

}  // namespace

TEST(Fields, KernelWeightsAddUpToOneOnAnyAxis) {
  for (const auto shape : {measure::KernelShape::kGaussian, measure::KernelShape::kLucy}) {
    for (const bool periodic : {false, true}) {
      const measure::GridAxis a{-0.01, 0.0007, 40, periodic};
      std::vector<measure::NodeWeight> w;
      for (const double x : {0.0, 0.00013, 0.0049, 0.0171}) {
        measure::axis_weights(a, {shape, 0.001}, x, w);
        double sum = 0.0;
        for (const auto& e : w) sum += e.weight * a.spacing;
        EXPECT_NEAR(sum, 1.0, 1e-14) << x;
      }
    }
  }
}

TEST(Fields, MassAndMomentumOnTheGridAreThoseOfTheBeadsInTheRegion) {
  // The periodic case's placed fill, every bead given a random velocity: the fields' integral
  // over the grid against the sums over the moving beads, for profiles and maps, both kernels.
  const config::Case c = config::parse_case(
      read_text(std::string(TALUS_SOURCE_DIR) + "/tests/data/tiny-periodic.toml"), "p.toml");
  std::vector<std::size_t> counts;
  const engine::Simulation placed = chute::first_fill(c.chute_input(), counts);
  engine::Simulation sim(c.table, c.walls, c.settings);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto& q = placed.particles();
  Totals beads;
  for (std::size_t i = 0; i < q.size(); ++i) {
    state::ParticleInit p;
    p.species = q.species[i];
    p.radius = q.radius[i];
    p.position = q.x[i];
    p.fixed = q.is_fixed(i);
    if (!p.fixed) p.velocity = {u(rng), u(rng), u(rng)};
    sim.add_particle(p);
    if (p.fixed) continue;
    beads.mass += q.mass[i];
    beads.momentum += q.mass[i] * p.velocity;
  }
  // The case's species: the glued 3 mm beads are one of them.
  const auto with_species = [&](output::FieldsSpec f) {
    f.labels.clear();
    f.diameters.clear();
    for (const auto& sp : c.species) {
      f.labels.push_back(state::species_label(sp, "glass"));
      f.diameters.push_back(sp.diameter);
    }
    return f;
  };
  for (const bool map : {false, true}) {
    for (const auto shape : {measure::KernelShape::kGaussian, measure::KernelShape::kLucy}) {
      output::FieldsWriter w("/nonexistent", with_species(flat_spec(map, shape, 0.0015)));
      w.observe(sim);
      const Totals grid = grid_totals(w);
      EXPECT_NEAR(grid.mass, beads.mass, 1e-10 * beads.mass) << map;
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(grid.momentum[a], beads.momentum[a], 1e-10 * beads.mass) << map << a;
    }
  }
  // A region of part of the period holds the beads whose centres lie in it.
  output::FieldsSpec part = with_species(flat_spec(false, measure::KernelShape::kGaussian, 0.001));
  part.s_lo = 0.01;
  part.s_hi = 0.02;
  output::FieldsWriter w("/nonexistent", part);
  w.observe(sim);
  double in = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!q.is_fixed(i) && q.x[i].x >= 0.01 && q.x[i].x < 0.02) in += q.mass[i];
  EXPECT_NEAR(grid_totals(w).mass, in, 1e-10 * in);
}

TEST(Fields, ALatticeAtRestHasItsPackingAndTheHydrostaticNormalStress) {
  // Ten layers of a simple cubic lattice of 3 mm beads on a plane, periodic across, settled
  // under gravity. In the bulk the packing is that of the
  // lattice, pi d^3 / 6 over its cell, and the normal stress carries the weight above:
  // sigma_nn(n) = -rho_b g (H - n), H the top of the lattice, rho_b its bulk density. The
  // packing holds to 0.2 %: a Gaussian of width c = d cut at 3c leaves a ripple of about
  // 1.5e-3 at the lattice's period (its cut's sidelobe there).
  const double d = 0.003, g = 9.81;
  // A linear spring of 2e4 N/m: contacts of 0.12 ms, damped at e = 0.1, so that 0.1 s brings
  // the column to rest; the bottom bead sinks 0.17 um under the nine above.
  const contact::PairTable table = test::hooke_glass_table(2e4, 0.1, 0.3);
  engine::Settings st = test::settings(5e-6, {0.0, 0.0, -g}, 6e-4);
  st.box.periodic = {true, true, false};
  st.box.lo = {0.0, -0.0075, 0.0};
  st.box.hi = {0.03, 0.0075, 0.0};
  engine::Simulation sim(table, {test::floor_wall()}, st);
  const int layers = 10;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < layers; ++k) {
        state::ParticleInit p;
        p.radius = 0.5 * d;
        p.position = {(i + 0.5) * d, -0.0075 + (j + 0.5) * d, (k + 0.5) * d};
        sim.add_particle(p);
      }
  for (int s = 0; s < 20000; ++s) sim.step();
  // The lattice as it rests: its mean layer spacing and its top.
  double top = 0.0, bottom = 1.0, speed = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    top = std::max(top, sim.particles().x[i].z);
    bottom = std::min(bottom, sim.particles().x[i].z);
    speed = std::max(speed, core::norm(sim.velocity(i)));
  }
  ASSERT_LT(speed, 1e-3);  // at rest: sqrt(g d) is 0.17 m/s
  const double a = (top - bottom) / (layers - 1), H = top + 0.5 * a;
  const double cell = d * d * a, mass = core::sphere_mass(0.5 * d, 2500.0);
  const double packing = core::kPi * d * d * d / 6.0 / cell, rho_b = mass / cell;
  output::FieldsSpec spec = flat_spec(false, measure::KernelShape::kGaussian, d);
  spec.labels = {"glass_3mm"};
  spec.diameters = {d};
  output::FieldsWriter w("/nonexistent", spec);
  w.observe(sim);
  int checked = 0;
  for (const auto& n : w.nodes()) {
    if (n.n < bottom + 2.0 * d || n.n > top - 2.0 * d) continue;  // the bulk, 2c from the ends
    ++checked;
    EXPECT_NEAR(n.volume, packing, 2e-3 * packing) << n.n;
    const double sigma_nn = n.contact[2] - (n.kinetic[2] - n.momentum.z * n.momentum.z / n.mass);
    const double hydrostatic = -rho_b * g * (H - n.n);
    EXPECT_NEAR(sigma_nn, hydrostatic, 0.01 * std::fabs(hydrostatic)) << n.n;
    EXPECT_NEAR(n.contact[3], 0.0, 1e-6 * std::fabs(hydrostatic));  // no shear at rest
  }
  EXPECT_GE(checked, 5);
}
