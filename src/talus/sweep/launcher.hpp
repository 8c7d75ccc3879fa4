#pragma once
// A sweep spread over the processes a cluster's launcher starts (core/launcher.hpp):
// `mpirun -np N talus sweep` or `srun -n N talus sweep`. Each process
// runs the runs whose number modulo N is its rank; they share the output folder (a cluster's
// shared file system), and rank 0 writes the tables once every rank has marked its share
// done there. A Slurm job array runs one point a task instead (sweep --point, then --tables:
// slurm_script writes the job).

#include <cstddef>
#include <filesystem>
#include <string>

#include "talus/core/launcher.hpp"

namespace talus::sweep {

// Marks rank `share.rank`'s share of the runs finished.
void mark_share_done(const std::filesystem::path& out_dir, const core::Share& share);
// Waits (polling, stopping on SIGINT or SIGTERM) until every rank has marked its share done;
// false when stopped first. Then removes the marks.
bool wait_for_shares(const std::filesystem::path& out_dir, const core::Share& share);

// A Slurm batch script for the sweep: a job array of one task per point (`talus sweep
// --point $SLURM_ARRAY_TASK_ID`) and, submitted with it to run after every task has ended,
// one job that writes the tables (`talus sweep --tables`). Run with bash it submits both
// (sbatch); Slurm runs its body with SLURM_ARRAY_TASK_ID set.
std::string slurm_script(const std::filesystem::path& talus, const std::filesystem::path& sweep,
                         const std::filesystem::path& out_dir, const std::string& name,
                         std::size_t points, int threads);

}  // namespace talus::sweep
