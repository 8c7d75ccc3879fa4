#pragma once
// The progress line of a long run on a terminal: simulated time, percentage, particles,
// particle-steps per second and time left. Only created when stderr is a terminal.

#include <chrono>
#include <cstdio>
#include <string>

#include "talus/engine/observer.hpp"

namespace talus::output {

class ProgressLine : public engine::Observer {
 public:
  // Shows progress from start_time to end_time (simulation time), under a label.
  ProgressLine(std::string label, double start_time, double end_time, std::FILE* out)
      : label_(std::move(label)), start_time_(start_time), end_time_(end_time), out_(out) {}
  std::string name() const override { return "progress"; }
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  double start_time_;
  double end_time_;
  std::FILE* out_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
  double particle_steps_ = 0.0;
  bool printed_ = false;
};

}  // namespace talus::output
