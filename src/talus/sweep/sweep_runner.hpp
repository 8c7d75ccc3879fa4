#pragma once
// Runs a sweep: every run as a separate `talus run` process, N at a time, each into its own
// folder exactly as `talus run` writes it. A run counts as finished only when its process
// exited cleanly and its files are complete; then a `.done` marker is written. Started again,
// a sweep skips the finished runs, goes on with those stopped that left checkpoints, and
// redoes the others from scratch. A failed run is reported with its error and does not stop
// the others.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "talus/sweep/sweep_spec.hpp"

namespace talus::sweep {

struct SweepOptions {
  std::filesystem::path out_dir;
  int jobs = 0;     // 0: one per core the process may use
  int threads = 0;  // OpenMP threads per run; 0: the cores the process may use over the jobs
  bool progress = false;
  std::filesystem::path talus;  // the talus executable to run
  // This process's share: the runs whose number modulo `ranks` is `rank` (launcher.hpp), or
  // those of one point alone.
  int rank = 0, ranks = 1;
  std::optional<std::size_t> point;
};

struct RunOutcome {
  // skipped: finished in an earlier sweep, or by another process of this one; interrupted:
  // stopped with the sweep by a signal (it goes on from its checkpoints when the sweep is run
  // again); pending: not started.
  enum class Status { kDone, kFailed, kSkipped, kInterrupted, kPending };
  std::string name;
  Status status = Status::kPending;
  int exit_code = 0;
  std::string error;  // the last line the run printed, for a failed run
  double wall_time = 0.0;
};

struct SweepResult {
  std::vector<RunOutcome> outcomes;                           // in the order of the runs
  std::size_t ran = 0, skipped = 0, failed = 0, stopped = 0;  // stopped: interrupted
  std::size_t changed = 0;  // runs redone: their values or base case changed since they ran
  int jobs = 1, threads_per_run = 1;
  bool interrupted = false;  // stopped by SIGINT or SIGTERM before all runs were started
  double wall_time = 0.0;
};

// The CPUs this process may run on (its affinity mask, as taskset sets it), at least 1.
int usable_cores();

inline std::filesystem::path run_dir(const std::filesystem::path& out, const RunSpec& r) {
  return out / "runs" / r.name;
}

SweepResult run_sweep(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                      const SweepOptions& options);

// The runs not in this process's share, as their folders tell: finished (.done: skipped),
// failed (.failed, with its error) or not run; counted into the result.
void outcomes_from_folders(const std::vector<RunSpec>& runs, const SweepOptions& options,
                           SweepResult& result);

}  // namespace talus::sweep
