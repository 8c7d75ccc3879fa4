#include "talus/sweep/sweep_runner.hpp"

#include <fmt/format.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <thread>

#include "talus/core/child_process.hpp"
#include "talus/core/stop_signal.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/io/checkpoint_file.hpp"

namespace talus::sweep {

namespace {

using Clock = std::chrono::steady_clock;

std::string last_line(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

// What a run is: its base case (the file and a hash of its text) and its --set values, kept
// in its folder's .run, so that a sweep started again after its values or its base case
// changed redoes the run instead of keeping results that no longer answer it.
std::string run_identity(const SweepSpec& spec, const RunSpec& run) {
  std::string text = fmt::format("base = {}\n", spec.base.string());
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a, stable across builds
  std::ifstream in(spec.base, std::ios::binary);
  for (char c; in.get(c);) hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  text += fmt::format("base_fnv1a = {:016x}\n", hash);
  for (const std::string& s : run.overrides) text += "set " + s + "\n";
  return text;
}

// Whether the run's folder holds a run of another identity (one without .run, from before
// the sweeps kept it, counts as the same).
bool changed_since(const std::filesystem::path& dir, const std::string& identity) {
  std::ifstream in(dir / ".run", std::ios::binary);
  if (!in) return false;
  const std::string kept((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return kept != identity;
}

// Starts `talus run` for one run; its output goes to the run's log.txt. The child dies with
// the sweep (PR_SET_PDEATHSIG), so a killed sweep leaves no run behind writing its files. A
// run cut off earlier that left checkpoints goes on from them (--resume).
pid_t start(const SweepSpec& spec, const RunSpec& run, const SweepOptions& o, int threads) {
  const std::filesystem::path dir = run_dir(o.out_dir, run);
  const bool resume = !io::list_checkpoints(dir / "checkpoint").empty();
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / ".failed");
  io::write_file_atomically(dir / ".run", run_identity(spec, run));
  std::vector<std::string> args = {
      o.talus.string(),       "run",     spec.base.string(), resume ? "--resume" : "--out",
      dir.string(),           "--quiet", "--no-figures",     "--threads",
      std::to_string(threads)};
  for (const std::string& s : run.overrides) {
    args.push_back("--set");
    args.push_back(s);
  }
  return core::start_child(args, dir / "log.txt");
}

// Whether run k is this process's to do.
bool in_share(const RunSpec& run, std::size_t k, const SweepOptions& o) {
  if (o.point) return run.point == *o.point;
  return static_cast<int>(k % static_cast<std::size_t>(o.ranks)) == o.rank;
}

// The runs still to do: a run that finished (its .done mark) is skipped; one cut off earlier
// goes on from its checkpoints, or else starts again from scratch; one whose values or base
// case changed since it ran starts again from scratch.
std::vector<std::size_t> runs_to_do(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                                    const SweepOptions& o, SweepResult& res) {
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    res.outcomes[k].name = runs[k].name;
    if (!in_share(runs[k], k, o)) continue;
    const auto dir = run_dir(o.out_dir, runs[k]);
    const std::string identity = run_identity(spec, runs[k]);
    if (std::filesystem::exists(dir) && changed_since(dir, identity)) {
      std::filesystem::remove_all(dir);
      ++res.changed;
    }
    if (std::filesystem::exists(dir / ".done")) {
      res.outcomes[k].status = RunOutcome::Status::kSkipped;
      ++res.skipped;
    } else {
      if (io::list_checkpoints(dir / "checkpoint").empty()) std::filesystem::remove_all(dir);
      todo.push_back(k);
    }
  }
  return todo;
}

// The sweep's progress line on stderr, at most twice a second.
class ProgressLine {
 public:
  ProgressLine(bool on, Clock::time_point t0) : on_(on), t0_(t0) {}
  void show(const SweepResult& res, std::size_t runs, std::size_t todo, std::size_t finished,
            std::size_t running, bool force) {
    if (!on_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - t0_).count();
    const std::size_t left = todo - finished;
    const double eta =
        finished ? elapsed / static_cast<double>(finished) * static_cast<double>(left) : 0.0;
    const auto secs = static_cast<long>(eta);
    fmt::print(stderr,
               "\rsweep: {} of {} runs done ({} from before), {} running, {} failed, "
               "{}{:02d}:{:02d}:{:02d} left ",
               res.skipped + finished - res.failed, runs, res.skipped, running, res.failed,
               finished ? "" : "~", secs / 3600, (secs / 60) % 60, secs % 60);
    std::fflush(stderr);
    printed_ = true;
  }
  void end() const {
    if (printed_) fmt::print(stderr, "\n");
  }

 private:
  bool on_;
  Clock::time_point t0_;
  Clock::time_point last_ = Clock::now() - std::chrono::seconds(10);
  bool printed_ = false;
};

// A run's outcome from its exit status and files: done (exit 0 and both summaries; marked
// .done so that a later sweep skips it), interrupted (stopped by the signal the sweep passed
// on while `stopping`), or failed, with the last line of its log.
void record_outcome(int status, const std::filesystem::path& dir, bool stopping, RunOutcome& out,
                    SweepResult& res) {
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const bool stopped = (WIFEXITED(status) && WEXITSTATUS(status) == core::kExitInterrupted) ||
                       (WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
  if (clean && std::filesystem::exists(dir / "summary.toml") &&
      std::filesystem::exists(dir / "summary.json")) {
    out.status = RunOutcome::Status::kDone;
    io::write_file_atomically(dir / ".done", fmt::format("{:.3f}\n", out.wall_time));
    ++res.ran;
  } else if (stopping && stopped) {
    out.status = RunOutcome::Status::kInterrupted;
    ++res.stopped;
  } else {
    out.status = RunOutcome::Status::kFailed;
    out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    out.error = last_line(dir / "log.txt");
    if (out.error.empty()) out.error = fmt::format("exit status {}", out.exit_code);
    // For the process that writes the tables, when it is not this one.
    io::write_file_atomically(dir / ".failed", fmt::format("{}\n{}\n", out.exit_code, out.error));
    ++res.failed;
  }
}

}  // namespace

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void outcomes_from_folders(const std::vector<RunSpec>& runs, const SweepOptions& o,
                           SweepResult& res) {
  res.outcomes.resize(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    RunOutcome& out = res.outcomes[k];
    out.name = runs[k].name;
    if (out.status != RunOutcome::Status::kPending) continue;
    const auto dir = run_dir(o.out_dir, runs[k]);
    if (std::filesystem::exists(dir / ".done")) {
      out.status = RunOutcome::Status::kSkipped;
      ++res.skipped;
    } else if (std::ifstream failed(dir / ".failed"); failed) {
      out.status = RunOutcome::Status::kFailed;
      failed >> out.exit_code;
      failed.ignore();
      std::getline(failed, out.error);
      ++res.failed;
    }
  }
}

SweepResult run_sweep(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                      const SweepOptions& o) {
  const auto t0 = Clock::now();
  SweepResult res;
  const int cores = usable_cores();
  res.jobs = o.jobs > 0 ? o.jobs : cores;
  // Threads per run so that jobs x threads does not oversubscribe the cores.
  res.threads_per_run = o.threads > 0 ? o.threads : std::max(1, cores / res.jobs);
  res.outcomes.resize(runs.size());
  const std::vector<std::size_t> todo = runs_to_do(spec, runs, o, res);

  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0, finished = 0;
  ProgressLine progress(o.progress, t0);
  bool stopping = false;
  while ((next < todo.size() && !stopping) || !running.empty()) {
    if (core::stop_requested() && !stopping) {
      // Stop cleanly: no new runs; the running ones finish their step and write partial files.
      stopping = true;
      res.interrupted = true;
      for (const auto& [pid, run] : running) kill(pid, SIGTERM);
    }
    while (!stopping && next < todo.size() && static_cast<int>(running.size()) < res.jobs) {
      const std::size_t k = todo[next++];
      running[start(spec, runs[k], o, res.threads_per_run)] = {k, Clock::now()};
    }
    progress.show(res, runs.size(), todo.size(), finished, running.size(), false);
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const auto [k, began] = it->second;
    running.erase(it);
    ++finished;
    RunOutcome& out = res.outcomes[k];
    out.wall_time = std::chrono::duration<double>(Clock::now() - began).count();
    record_outcome(status, run_dir(o.out_dir, runs[k]), stopping, out, res);
  }
  progress.show(res, runs.size(), todo.size(), finished, running.size(), true);
  progress.end();
  res.wall_time = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace talus::sweep
