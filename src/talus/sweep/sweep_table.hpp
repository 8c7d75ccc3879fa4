#pragma once
// The sweep's tables: sweep.csv (one row per run: axis values, seed, achieved fill, phi and
// mass per bin, S, particle accounting, wall time), sweep_points.csv (per point: mean and
// standard error over the replicates) and report.md (the figures and the table).

#include <filesystem>
#include <vector>

#include "talus/sweep/sweep_runner.hpp"
#include "talus/sweep/sweep_spec.hpp"

namespace talus::sweep {

void write_sweep_tables(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                        const SweepResult& result, const std::filesystem::path& out_dir);

// Quotes a CSV field when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s);

}  // namespace talus::sweep
