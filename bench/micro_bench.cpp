// Google Benchmark micro-benchmarks: the contact law, the neighbour build and one full step;
// and what two threads can give on this machine, the ceiling for the engine's own scaling.

#include <benchmark/benchmark.h>
#include <omp.h>

#include <atomic>

#include "dense_bed.hpp"
#include "talus/contact/hertz_mindlin.hpp"
#include "talus/integrate/velocity_verlet.hpp"

using namespace talus;

static void BM_HertzMindlinContact(benchmark::State& state) {
  contact::PairTable table({state::Material{"glass", 2500.0, 5e6, 0.45}});
  table.set(0, 0,
            contact::HertzMindlin::mix(table.materials()[0], table.materials()[0], 0.9, 0.3, 0.0));
  contact::Kinematics k;
  k.overlap = 1e-5;
  k.normal = {0.0, 0.0, 1.0};
  k.v_rel = {0.01, 0.002, 0.05};
  k.w_lever = {0.001, 0.0, 0.0};
  k.r_eff = 6e-4;
  k.m_eff = 8e-6;
  core::Vec3 xi{1e-7, 0.0, 0.0};
  // The law alone: the pair's parameters are looked up once, as the force loops do per run of
  // lanes, not per contact.
  const contact::HertzMindlin::Params& params = table.params<contact::HertzMindlin>(0, 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(k);
    const auto c = contact::HertzMindlin::force(params, k, 1e-5, xi);
    benchmark::DoNotOptimize(c);
    xi *= 0.5;  // keep the spring bounded and the branch realistic
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HertzMindlinContact);

static void BM_NeighborBuild(benchmark::State& state) {
  engine::Simulation s = bench::dense_bed(16, 40, 0);
  neighbor::VerletList list;
  for (auto _ : state) {
    list.build(s.particles(), 0.0006);
    benchmark::DoNotOptimize(list.second.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.particles().size()));
}
BENCHMARK(BM_NeighborBuild)->Unit(benchmark::kMillisecond);

static void BM_DenseBedStep(benchmark::State& state) {
  engine::Simulation s = bench::dense_bed();
  for (auto _ : state) s.step();
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(s.particles().size()));
}
BENCHMARK(BM_DenseBedStep)->Unit(benchmark::kMillisecond);

// The machine's side of the scaling on 2 threads. A step of the dense periodic case opens
// about three parallel regions (each threads' start and join) and ends its pair loop's first
// half at a barrier; every cache line one thread wrote and the other reads crosses between
// their cores; and a stream over the particles, such as the kick and drift, scales only as
// far as the two cores share their way to memory.

// One OpenMP parallel region opened and closed, on Arg(0) threads.
static void BM_ParallelRegion(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  if (omp_get_num_procs() < threads) return state.SkipWithError("fewer cores than threads");
  for (auto _ : state) {
#pragma omp parallel num_threads(threads)
    benchmark::DoNotOptimize(omp_get_thread_num());
  }
}
BENCHMARK(BM_ParallelRegion)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// A cache line passed from one thread to the other and back, 1000 times an iteration: the
// time a line written on one core takes to be read on the other, twice.
static void BM_CoreToCoreRoundTrip(benchmark::State& state) {
  if (omp_get_num_procs() < 2) return state.SkipWithError("needs 2 cores");
  constexpr long kRounds = 1000;
  alignas(64) std::atomic<long> token{0};
  for (auto _ : state) {
    token.store(0);
#pragma omp parallel num_threads(2)
    {
      const long me = omp_get_thread_num();
      for (long r = 0; r < kRounds; ++r) {
        // Thread 0 passes the token on odd values, thread 1 hands it back on even ones.
        while (token.load(std::memory_order_acquire) != 2 * r + me) {
        }
        token.store(2 * r + me + 1, std::memory_order_release);
      }
    }
  }
  state.counters["round_trip"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kRounds,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CoreToCoreRoundTrip)->Unit(benchmark::kMicrosecond);

// The kick and drift of as many particles as the dense periodic case has (21,089), stand-alone
// on Arg(0) threads: each thread's particles stay in its own core's cache from one call to the
// next, as they do not in a step, where the pair loop reads its neighbours' too.
static void BM_KickDrift(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  if (omp_get_num_procs() < threads) return state.SkipWithError("fewer cores than threads");
  state::ParticleStore p;
  for (int i = 0; i < 21089; ++i)
    p.add({0, 0, 0.001, {1e-3 * i, 0.0, 0.0}, {0.1, 0.0, 0.0}, {}}, 2500.0);
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  for (auto _ : state) benchmark::DoNotOptimize(integrate::kick_drift(p, 1e-5, {}, true));
  omp_set_num_threads(before);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(p.size()));
}
BENCHMARK(BM_KickDrift)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Arithmetic alone on Arg(0) threads, each the same work on its own registers: 16 chains of
// 50,000 dependent multiply-adds a thread and iteration (about 90 us, against the region's
// 3 us), nothing shared, no memory. The time on 2 threads against 1 is what two threads lose
// here to the cores themselves (one physical core shared as two, a lower clock with both
// busy); what the dense case loses beyond that is its data crossing between the cores and
// its waits.
static void BM_ArithmeticOnEachCore(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  if (omp_get_num_procs() < threads) return state.SkipWithError("fewer cores than threads");
  constexpr int kChains = 16;
  constexpr int kLength = 50000;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads)
    {
      double a[kChains];
      for (int c = 0; c < kChains; ++c) a[c] = 1.0 + c;
      for (int k = 0; k < kLength; ++k) {
        for (int c = 0; c < kChains; ++c) a[c] = a[c] * 0.999999 + 1e-7;
      }
      benchmark::DoNotOptimize(a);
    }
  }
}
BENCHMARK(BM_ArithmeticOnEachCore)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
