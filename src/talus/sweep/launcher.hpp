#pragma once
// A sweep spread over the processes a cluster's launcher starts: `mpirun -np N talus sweep`
// (Open MPI, its ranks told by OMPI_COMM_WORLD_RANK and _SIZE, the job by PMIX_NAMESPACE) or
// `srun -n N talus sweep` (Slurm, SLURM_PROCID and SLURM_NTASKS in a job step). Each process
// runs the runs whose number modulo N is its rank; they share the output folder (a cluster's
// shared file system), and rank 0 writes the tables once every rank has marked its share
// done there. A Slurm job array runs one point a task instead (sweep --point, then --tables:
// slurm_script writes the job).

#include <cstddef>
#include <filesystem>
#include <string>

namespace talus::sweep {

struct Share {
  int rank = 0;
  int ranks = 1;
  std::string job;       // the launch's name, the same in every rank (their marks' folder)
  std::string launcher;  // "mpirun", "srun", or empty for a process on its own
};

// The share of this process from the launcher's environment; ranks = 1 when none launched it.
Share launched_share();

// Removes the launcher's variables from this process's environment, so that the runs the
// sweep starts do not inherit them (each is a process of its own, not a rank).
void forget_launcher();

// Marks rank `share.rank`'s share of the runs finished.
void mark_share_done(const std::filesystem::path& out_dir, const Share& share);
// Waits (polling, stopping on SIGINT or SIGTERM) until every rank has marked its share done;
// false when stopped first. Then removes the marks.
bool wait_for_shares(const std::filesystem::path& out_dir, const Share& share);

// A Slurm batch script for the sweep: a job array of one task per point (`talus sweep
// --point $SLURM_ARRAY_TASK_ID`) and, submitted with it to run after every task has ended,
// one job that writes the tables (`talus sweep --tables`). Run with bash it submits both
// (sbatch); Slurm runs its body with SLURM_ARRAY_TASK_ID set.
std::string slurm_script(const std::filesystem::path& talus, const std::filesystem::path& sweep,
                         const std::filesystem::path& out_dir, const std::string& name,
                         std::size_t points, int threads);

}  // namespace talus::sweep
