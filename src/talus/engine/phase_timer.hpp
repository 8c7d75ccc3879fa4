#pragma once
// Wall time per phase of the time step, for the summary and the benchmarks.

#include <array>
#include <chrono>
#include <string_view>

namespace talus::engine {

// kCommunicate: a run split over ranks sending its ghosts and agreeing on its rebuilds.
enum class Phase {
  kIntegrate,
  kNeighbor,
  kPairForces,
  kWallForces,
  kUpdaters,
  kObservers,
  kCommunicate,
  kCount
};

inline constexpr std::array<std::string_view, static_cast<std::size_t>(Phase::kCount)> kPhaseNames =
    {"integrate", "neighbor", "pair_forces", "wall_forces", "updaters", "observers", "communicate"};

class PhaseTimes {
 public:
  using Clock = std::chrono::steady_clock;

  void add(Phase p, Clock::duration d) {
    seconds_[static_cast<std::size_t>(p)] += std::chrono::duration<double>(d).count();
  }
  double seconds(Phase p) const { return seconds_[static_cast<std::size_t>(p)]; }
  double total() const {
    double s = 0.0;
    for (double x : seconds_) s += x;
    return s;
  }

 private:
  std::array<double, static_cast<std::size_t>(Phase::kCount)> seconds_{};
};

// Adds the time from construction to destruction to one phase.
class ScopedPhase {
 public:
  ScopedPhase(PhaseTimes& times, Phase phase)
      : times_(times), phase_(phase), start_(PhaseTimes::Clock::now()) {}
  ~ScopedPhase() { times_.add(phase_, PhaseTimes::Clock::now() - start_); }
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  PhaseTimes& times_;
  Phase phase_;
  PhaseTimes::Clock::time_point start_;
};

}  // namespace talus::engine
