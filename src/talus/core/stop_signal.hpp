#pragma once
// A clean stop on SIGINT or SIGTERM: the handler only records the signal; the run loop sees
// it at the end of the current step, finishes its files as partial results and returns.

#include <atomic>
#include <csignal>
#include <stdexcept>

namespace talus::core {

inline std::atomic<int>& stop_signal() {
  static std::atomic<int> s{0};
  return s;
}

inline bool stop_requested() { return stop_signal().load(std::memory_order_relaxed) != 0; }

extern "C" inline void talus_record_stop(int sig) {
  stop_signal().store(sig, std::memory_order_relaxed);
}

// Installs the handler for SIGINT and SIGTERM (the command line does, once).
inline void install_stop_handlers() {
  std::signal(SIGINT, talus_record_stop);
  std::signal(SIGTERM, talus_record_stop);
}

// Exit status of a run or sweep stopped by a signal (partial results written).
inline constexpr int kExitInterrupted = 4;

// A signal that came while the case was being read or set up, before any step: there is
// nothing to keep, and the work stops where it is (a long dump, a large fill).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws Interrupted, saying what was under way, once a stop was requested.
inline void stop_if_requested(const char* doing) {
  if (stop_requested()) throw Interrupted(doing);
}

}  // namespace talus::core
