#include "talus/output/progress.hpp"

#include <fmt/format.h>

#include "talus/engine/simulation.hpp"

namespace talus::output {

void ProgressLine::observe(const engine::Simulation& sim) {
  particle_steps_ += static_cast<double>(sim.particles().mobile_count());
  if (sim.step_count() % 64 != 0) return;
  const auto now = Clock::now();
  if (now - last_ < std::chrono::milliseconds(500)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = (sim.time() - start_time_) / (end_time_ - start_time_);
  const double left = done > 0.0 ? elapsed * (1.0 - done) / done : 0.0;
  const auto secs = static_cast<long>(left);
  fmt::print(out_,
             "\rt = {:.4f} s  {:5.1f} %  {} particles  {:.3g} particle-steps/s  "
             "{:02d}:{:02d}:{:02d} left ",
             sim.time(), 100.0 * done, sim.particles().size(), particle_steps_ / elapsed,
             secs / 3600, (secs / 60) % 60, secs % 60);
  std::fflush(out_);
  printed_ = true;
}

void ProgressLine::finish(const engine::Simulation&) {
  if (printed_) fmt::print(out_, "\n");
}

}  // namespace talus::output
