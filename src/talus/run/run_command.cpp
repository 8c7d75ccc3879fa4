#include "talus/run/run_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "talus/chute/chute_output.hpp"
#include "talus/config/case_file.hpp"
#include "talus/core/comm.hpp"
#include "talus/core/error.hpp"
#include "talus/core/launcher.hpp"
#include "talus/core/stop_signal.hpp"
#include "talus/run/results_folder.hpp"
#include "talus/run/run_case.hpp"

namespace talus::run {

namespace {

void print_report(const config::Case& c, const RunRequest& q, const RunOptions& opt,
                  const CaseResult& r) {
  if (c.chute) fmt::print("{}\n", chute::chute_report(r.summary));
  if (!r.figures.empty()) fmt::print("{}\n", r.figures);
  fmt::print(
      "{}: {} steps to t = {:.6g} s in {:.3g} s wall time, {:.3g} particle-steps/s "
      "({} threads)\nresults in {}\n",
      q.case_file, r.run.steps, r.summary["simulated_time"].value_or(0.0), r.run.wall_time,
      r.run.particle_steps_per_second(), r.summary["threads"].value_or(0), opt.out_dir.string());
  if (!r.resumed_from.empty()) fmt::print("resumed from {}\n", r.resumed_from);
}

}  // namespace

namespace {

int run_one(const RunRequest& q, core::Comm* comm) {
  std::string out = q.out;
  std::vector<std::string> sets = q.sets;
  if (!q.resume.empty()) {
    if (!out.empty() && std::filesystem::path(out) != std::filesystem::path(q.resume))
      throw core::InputError("--resume", 0,
                             "--resume DIR writes into DIR: leave --out out or give the same");
    if (q.overwrite)
      throw core::InputError("--overwrite", 0,
                             "--overwrite starts afresh and --resume goes on: give one of them");
    out = q.resume;
    // The run goes on with the options it was started with, and any given now on top.
    if (const auto record = read_run_record(std::filesystem::path(out) / "checkpoint"))
      sets = sets_for_resume(record->sets, q.sets);
  }
  const config::Case c = config::load_case(q.case_file, sets);
  for (const std::string& w : c.warnings) fmt::print(stderr, "warning: {}\n", w);
  RunOptions opt;
  opt.out_dir = out.empty()
                    ? std::filesystem::path("out") / std::filesystem::path(q.case_file).stem()
                    : std::filesystem::path(out);
  opt.threads = q.threads;
  opt.progress = !q.quiet && isatty(fileno(stderr));
  opt.figures = q.figures;
  opt.resume = !q.resume.empty();
  opt.overwrite = q.overwrite;
  opt.record = {q.case_file, sets};
  opt.comm = comm;
  const bool root = comm == nullptr || comm->rank() == 0;
  if (!root) opt.progress = false;
  const CaseResult r = run_case(c, opt);
  if (!root) return r.interrupted ? core::kExitInterrupted : 0;
  // What the run found wrong as it went (the case's own warnings came first).
  if (const auto* all = r.summary["warnings"].as_array()) {
    for (std::size_t k = c.warnings.size(); k < all->size(); ++k)
      fmt::print(stderr, "warning: {}\n", (*all)[k].value_or(std::string()));
  }
  if (!q.quiet) print_report(c, q, opt, r);
  if (r.interrupted) {
    fmt::print(stderr,
               "stopped by signal {}: partial results in {} (summary.json status \"interrupted\"); "
               "go on with: talus run {} --resume {}\n",
               core::stop_signal().load(), opt.out_dir.string(), q.case_file, opt.out_dir.string());
    return core::kExitInterrupted;
  }
  return 0;
}

}  // namespace

int run_command(const RunRequest& q) {
  const core::Share share = core::launched_share();
  if (share.ranks <= 1) return run_one(q, nullptr);
  if (!core::built_with_mpi())
    throw core::InputError(
        "", 0,
        fmt::format("talus run was started as {} ranks by {}, but this talus was built without "
                    "MPI, so each would run the whole case: install libopenmpi-dev (make deps) "
                    "and rebuild, run it as one process (its threads use the cores), or spread a "
                    "study's runs with {} talus sweep",
                    share.ranks, share.launcher, share.launcher));
  const std::unique_ptr<core::Comm> comm = core::mpi_world();
  // An error on one rank would leave the others waiting at their next message: it ends them
  // all. Bad input is found on every rank alike, and rank 0 says so.
  try {
    return run_one(q, comm.get());
  } catch (const core::InputError& e) {
    // The others wait for rank 0 to say it and end them; one whose input error rank 0 did not
    // have says its own after a while.
    if (comm->rank() == 0) {
      fmt::print(stderr, "error: {}\n", e.what());
    } else {
      std::this_thread::sleep_for(std::chrono::seconds(3));
      fmt::print(stderr, "error (rank {} of {}): {}\n", comm->rank(), comm->size(), e.what());
    }
    std::fflush(stderr);
    comm->abort(2);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error (rank {} of {}): {}\n", comm->rank(), comm->size(), e.what());
    std::fflush(stderr);
    comm->abort(3);
  }
  return 3;  // not reached: abort ends every rank
}

}  // namespace talus::run
