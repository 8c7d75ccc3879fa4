#pragma once
// When an observer is called (engine::run_until): after every step (the default), every n
// steps (counting from step 0, so a simulation's first state is one of them), or every T
// seconds of simulated time from a start that an event sets (the first step at or after each
// multiple; a chute's monitors start at the release and are idle until then).

#include <cstdint>

#include "talus/core/archive.hpp"

namespace talus::engine {

class Trigger {
 public:
  static Trigger every_step() { return every_steps(1); }
  static Trigger every_steps(std::uint64_t n) {
    Trigger t;
    t.kind_ = Kind::kSteps;
    t.every_ = n > 0 ? n : 1;
    return t;
  }
  // Idle until start() is called.
  static Trigger interval(double seconds) {
    Trigger t;
    t.kind_ = Kind::kInterval;
    t.interval_ = seconds;
    t.active_ = false;
    return t;
  }

  // The event an interval counts from: fires at the first step at or after `time`, then every
  // interval after it.
  void start(double time) {
    next_ = time;
    active_ = true;
  }

  // Whether the observer is due at the state the step `step` (at `time`, after steps of `dt`)
  // left; an interval moves on to its next time when it is. Half a step of tolerance against
  // the rounding of the times.
  bool fire(std::uint64_t step, double time, double dt) {
    if (kind_ == Kind::kSteps) return step % every_ == 0;
    if (!active_ || time < next_ - 0.5 * dt) return false;
    next_ += interval_;
    return true;
  }

  // What changes as it fires, for a checkpoint.
  void save(core::ArchiveWriter& out) const {
    out.put(next_);
    out.put(static_cast<std::uint8_t>(active_));
  }
  void restore(core::ArchiveReader& in) {
    in.get(next_);
    active_ = in.get<std::uint8_t>() != 0;
  }

 private:
  enum class Kind : std::uint8_t { kSteps, kInterval };
  Kind kind_ = Kind::kSteps;
  std::uint64_t every_ = 1;  // steps
  double interval_ = 0.0;    // s
  double next_ = 0.0;        // s: the next time an interval fires
  bool active_ = true;
};

}  // namespace talus::engine
