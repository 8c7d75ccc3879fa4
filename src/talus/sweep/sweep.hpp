#pragma once
// `talus sweep` and `talus plot` as library calls: the command line only parses arguments.

#include <filesystem>
#include <string>

#include "talus/sweep/sweep_runner.hpp"

namespace talus::sweep {

// Runs (or resumes) a sweep, writes its tables and figures, prints an account to stdout.
// Returns the exit status: 0 when every run finished, 1 when any failed.
int sweep_command(const std::filesystem::path& file, SweepOptions options);

// Checks every run's case (the base with its values) and prints the runs, running none.
// Returns 0 when all are valid, 2 otherwise.
int dry_run(const std::filesystem::path& file);

// Draws the figures of a sweep folder (sweep.csv) or of a chute run folder (bins.csv).
std::string plot_command(const std::filesystem::path& dir);

}  // namespace talus::sweep
