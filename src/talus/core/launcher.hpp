#pragma once
// The processes a cluster's launcher starts: `mpirun -np N` (Open MPI: OMPI_COMM_WORLD_RANK
// and _SIZE, the job by PMIX_NAMESPACE) or `srun -n N` (Slurm: SLURM_PROCID and SLURM_NTASKS
// in a job step), told from the environment each process gets. Talus is not linked against
// MPI for this.

#include <string>

namespace talus::core {

struct Share {
  int rank = 0;
  int ranks = 1;
  std::string job;       // the launch's name, the same in every rank (safe as a folder name)
  std::string launcher;  // "mpirun", "srun", or empty for a process on its own
};

// The share of this process from the launcher's environment; ranks = 1 when none launched it.
Share launched_share();

// Removes the launcher's variables from this process's environment, so that the processes it
// starts do not inherit them (each is a process of its own, not a rank).
void forget_launcher();

}  // namespace talus::core
