#include "talus/sweep/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "talus/config/case_file.hpp"
#include "talus/core/error.hpp"
#include "talus/core/stop_signal.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/run/figures.hpp"
#include "talus/sweep/launcher.hpp"
#include "talus/sweep/sweep_table.hpp"

namespace talus::sweep {

int sweep_command(const std::filesystem::path& file, SweepOptions options, bool tables_only) {
  const SweepSpec spec = load_sweep(file);
  const std::vector<RunSpec> runs = expand(spec);
  if (options.out_dir.empty()) options.out_dir = std::filesystem::path("out") / file.stem();
  if (options.point && *options.point >= point_count(spec))
    throw core::InputError("", 0,
                           fmt::format("--point {}: the sweep has points 0 to {}", *options.point,
                                       point_count(spec) - 1));
  std::filesystem::create_directories(options.out_dir);
  // Under mpirun or srun, this process's share of the runs, one run at a time with the
  // rank's cores; its runs are processes of their own, not ranks.
  const core::Share launched = core::launched_share();
  if (launched.ranks > 1 && (options.point || tables_only))
    throw core::InputError("", 0,
                           fmt::format("--point and --tables are for one process (a job array's "
                                       "task), not for the {} ranks of {}",
                                       launched.ranks, launched.launcher));
  const core::Share share = options.point || tables_only ? core::Share{} : launched;
  if (share.ranks > 1) {
    options.rank = share.rank;
    options.ranks = share.ranks;
    if (options.jobs == 0) options.jobs = 1;
  }
  core::forget_launcher();
  SweepResult res;
  if (tables_only) {
    res.outcomes.resize(runs.size());
  } else {
    res = run_sweep(spec, runs, options);
  }
  const std::string mine = fmt::format(
      "{} run now, {} finished before, {} failed, {} interrupted, in {:.1f} s, {} at "
      "a time with {} thread(s) each",
      res.ran, res.skipped, res.failed, res.stopped, res.wall_time, res.jobs, res.threads_per_run);
  if (share.ranks > 1 && !res.interrupted) mark_share_done(options.out_dir, share);
  if (share.ranks > 1 && share.rank != 0) {
    fmt::print("{}: rank {} of {} ({}): {}\n", file.string(), share.rank, share.ranks,
               share.launcher, mine);
    return res.interrupted ? core::kExitInterrupted : 0;
  }
  if (options.point) {
    fmt::print("{}: point {}: {}\n", file.string(), *options.point, mine);
    for (const RunOutcome& o : res.outcomes) {
      if (o.status == RunOutcome::Status::kFailed)
        fmt::print("failed: {} (exit {}): {}\n", o.name, o.exit_code, o.error);
    }
    return res.interrupted ? core::kExitInterrupted : res.failed ? 1 : 0;
  }
  if (share.ranks > 1 && !res.interrupted && !wait_for_shares(options.out_dir, share))
    res.interrupted = true;
  // The runs of the other ranks, of the job array's tasks, or of earlier sweeps.
  const std::size_t ran = res.ran;
  outcomes_from_folders(runs, options, res);
  const std::string significance = write_sweep_tables(spec, runs, res, options.out_dir);
  if (res.changed)
    fmt::print(
        "{}: {} run(s) redone from scratch: their values or the base case changed since "
        "they ran\n",
        file.string(), res.changed);
  fmt::print(
      "{}: {} runs over {} points ({} run now{}, {} finished before{}, {} failed, {} "
      "interrupted) in {:.1f} s, {} at a time with {} thread(s) each\n",
      file.string(), runs.size(), point_count(spec), ran,
      share.ranks > 1 ? fmt::format(" by rank 0 of {} ({})", share.ranks, share.launcher) : "",
      res.skipped, share.ranks > 1 ? " or by the other ranks" : "", res.failed, res.stopped,
      res.wall_time, res.jobs, res.threads_per_run);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (res.outcomes[k].status == RunOutcome::Status::kFailed)
      fmt::print("failed: {} (exit {}): {}\n", runs[k].name, res.outcomes[k].exit_code,
                 res.outcomes[k].error);
  }
  fmt::print("{}{}\nresults in {} (sweep.csv, sweep_points.csv, significance.csv{}, report.md)\n",
             significance, plot_command(options.out_dir), options.out_dir.string(),
             spec.mode == SweepSpec::Mode::kScreen || spec.mode == SweepSpec::Mode::kOneAtATime
                 ? ", effects.csv"
                 : "");
  if (res.interrupted) {
    std::size_t pending = 0;
    for (const RunOutcome& o : res.outcomes) pending += o.status == RunOutcome::Status::kPending;
    fmt::print(
        "stopped by a signal: {} run(s) stopped with their checkpoints, {} not started; go on "
        "with: talus sweep {} --out {}\n",
        res.stopped, pending, file.string(), options.out_dir.string());
    return core::kExitInterrupted;
  }
  return res.failed ? 1 : 0;
}

int emit_slurm(const std::filesystem::path& file, SweepOptions options) {
  const SweepSpec spec = load_sweep(file);
  if (options.out_dir.empty()) options.out_dir = std::filesystem::path("out") / file.stem();
  std::filesystem::create_directories(options.out_dir);
  const std::filesystem::path out = std::filesystem::absolute(options.out_dir);
  const std::filesystem::path script = out / "slurm.sh";
  io::write_file_atomically(script, slurm_script(options.talus, std::filesystem::absolute(file),
                                                 out, file.stem().string(), point_count(spec),
                                                 options.threads > 0 ? options.threads : 1));
  std::filesystem::permissions(script, std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add);
  fmt::print(
      "{}: a Slurm job array of {} tasks (one per point) and a tables job after it, in {}\n"
      "submit with: bash {}\n",
      file.string(), point_count(spec), script.string(), script.string());
  return 0;
}

int dry_run(const std::filesystem::path& file) {
  const SweepSpec spec = load_sweep(file);
  int bad = 0;
  for (const RunSpec& r : expand(spec)) {
    try {
      config::load_case(spec.base.string(), r.overrides);
      fmt::print("{}: {}\n", r.name, fmt::join(r.overrides, " "));
    } catch (const core::InputError& e) {
      fmt::print("{}: {}\n  invalid: {}\n", r.name, fmt::join(r.overrides, " "), e.what());
      ++bad;
    }
  }
  fmt::print("{}: {} runs over {} points, {} invalid\n", file.string(), expand(spec).size(),
             point_count(spec), bad);
  return bad ? 2 : 0;
}

std::string plot_command(const std::filesystem::path& dir) {
  if (std::filesystem::exists(dir / "sweep.csv")) return run::draw_figures("plot_sweep.py", dir);
  if (std::filesystem::exists(dir / "bins.csv")) return run::draw_chute_figures(dir);
  throw core::InputError(
      "", 0,
      fmt::format("{}: neither a sweep folder (sweep.csv) nor a chute run (bins.csv)",
                  dir.string()));
}

}  // namespace talus::sweep
