// Google Benchmark micro-benchmarks: the contact law, the neighbour build and one full step.

#include <benchmark/benchmark.h>

#include "dense_bed.hpp"
#include "talus/contact/hertz_mindlin.hpp"

using namespace talus;

static void BM_HertzMindlinContact(benchmark::State& state) {
  state::PairTable table({state::Material{"glass", 2500.0, 5e6, 0.45}});
  table.set(0, 0, {0.9, 0.3, 0.0});
  contact::Kinematics k;
  k.overlap = 1e-5;
  k.normal = {0.0, 0.0, 1.0};
  k.v_rel = {0.01, 0.002, 0.05};
  k.w_lever = {0.001, 0.0, 0.0};
  k.r_eff = 6e-4;
  k.m_eff = 8e-6;
  core::Vec3 xi{1e-7, 0.0, 0.0};
  for (auto _ : state) {
    benchmark::DoNotOptimize(k);
    const auto c = contact::hertz_mindlin(table(0, 0), k, 1e-5, xi);
    benchmark::DoNotOptimize(c);
    xi *= 0.5;  // keep the spring bounded and the branch realistic
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HertzMindlinContact);

static void BM_NeighborBuild(benchmark::State& state) {
  sim::Simulation s = bench::dense_bed(16, 40, 0);
  neighbor::VerletList list;
  for (auto _ : state) {
    list.build(s.particles(), 0.0006);
    benchmark::DoNotOptimize(list.second.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.particles().size()));
}
BENCHMARK(BM_NeighborBuild)->Unit(benchmark::kMillisecond);

static void BM_DenseBedStep(benchmark::State& state) {
  sim::Simulation s = bench::dense_bed();
  for (auto _ : state) s.step();
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.particles().size()));
}
BENCHMARK(BM_DenseBedStep)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
