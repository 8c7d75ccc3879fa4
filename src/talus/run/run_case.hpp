#pragma once
// Runs a case as `talus run` does: builds the simulation, attaches the writers the case asks
// for, runs to the end time and writes summary.json into the output folder.

#include <cstdio>
#include <filesystem>

#include <string>
#include "talus/core/comm.hpp"

#include <toml++/toml.h>

#include "talus/config/case_file.hpp"
#include "talus/engine/runner.hpp"
#include "talus/run/results_folder.hpp"

namespace talus::run {

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 1;        // OpenMP threads; 0: OpenMP's default (one per core)
  bool progress = false;  // show the progress line on stderr
  bool figures = true;    // draw the chute figures (PNG) after a chute run
  // Go on from the newest usable checkpoint in out_dir/checkpoint (an earlier run of the
  // same case into out_dir that was stopped, killed or finished).
  bool resume = false;
  // A fresh run replaces an earlier run's results in out_dir (else it is refused).
  bool overwrite = false;
  // The command line, kept in the checkpoint folder for --resume (none when case_file is empty).
  RunRecord record;
  // The ranks of a run split over them (mpirun -np N talus run): rank 0 writes the files.
  // Null, or one rank, for a run of one process.
  core::Comm* comm = nullptr;
};

struct CaseResult {
  engine::RunResult run;
  toml::table summary;
  std::string figures;       // what drawing the figures said (empty when none were asked for)
  bool interrupted = false;  // stopped by SIGINT or SIGTERM; the files hold partial results
  std::string resumed_from;  // the checkpoint the run went on from (empty: from the start)
};

// Builds the simulation of a case (particles added, not yet stepped).
engine::Simulation build_simulation(const config::Case& c);

// Runs the case into options.out_dir, which it holds locked (io::FolderLock) until it returns.
CaseResult run_case(const config::Case& c, const RunOptions& options);

}  // namespace talus::run
