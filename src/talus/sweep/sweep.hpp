#pragma once
// `talus sweep` and `talus plot` as library calls: the command line only parses arguments.

#include <filesystem>
#include <string>

#include "talus/sweep/sweep_runner.hpp"

namespace talus::sweep {

// Runs (or resumes) a sweep, writes its tables and figures, prints an account to stdout.
// Returns the exit status: 0 when every run finished, 1 when any failed, 4 when stopped by a
// signal. Under mpirun or srun (launcher.hpp) each rank runs its share and rank 0 writes the
// tables; with options.point, the runs of that point alone and no tables; tables_only: no
// runs, the tables from the run folders as they are.
int sweep_command(const std::filesystem::path& file, SweepOptions options,
                  bool tables_only = false);

// Writes OUT/slurm.sh (launcher.hpp's slurm_script) and says how to submit it.
int emit_slurm(const std::filesystem::path& file, SweepOptions options);

// Checks every run's case (the base with its values) and prints the runs, running none.
// Returns 0 when all are valid, 2 otherwise.
int dry_run(const std::filesystem::path& file);

// Draws the figures of a sweep folder (sweep.csv) or of a chute run folder (bins.csv).
std::string plot_command(const std::filesystem::path& dir);

}  // namespace talus::sweep
