#include "talus/core/launcher.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <vector>

namespace talus::core {

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

int number(const char* text, int fallback) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  return end != text && *end == '\0' && v >= 0 && v < (1L << 30) ? static_cast<int>(v) : fallback;
}

}  // namespace

Share launched_share() {
  Share s;
  if (const char* size = env("OMPI_COMM_WORLD_SIZE")) {
    s.launcher = "mpirun";
    s.ranks = number(size, 1);
    s.rank = number(env("OMPI_COMM_WORLD_RANK") ? env("OMPI_COMM_WORLD_RANK") : "", 0);
    const char* job =
        env("PMIX_NAMESPACE") ? env("PMIX_NAMESPACE") : env("OMPI_MCA_ess_base_jobid");
    s.job = job ? job : "mpirun";
  } else if (env("SLURM_STEP_ID") && env("SLURM_NTASKS") && env("SLURM_PROCID")) {
    s.launcher = "srun";
    s.ranks = number(env("SLURM_NTASKS"), 1);
    s.rank = number(env("SLURM_PROCID"), 0);
    s.job = fmt::format("{}.{}", env("SLURM_JOB_ID") ? env("SLURM_JOB_ID") : "job",
                        env("SLURM_STEP_ID"));
  }
  if (s.ranks < 1 || s.rank >= s.ranks) s = Share{};
  // The job's name becomes a folder: keep it to safe characters.
  for (char& c : s.job) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  }
  return s;
}

void forget_launcher() {
  std::vector<std::string> names;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    for (const char* prefix : {"OMPI_", "PMIX_", "PMI_", "SLURM_PROCID", "SLURM_STEP",
                               "SLURM_NTASKS", "SLURM_LOCALID", "SLURM_NODEID"}) {
      if (name.rfind(prefix, 0) == 0) names.push_back(name);
    }
  }
  for (const std::string& n : names) unsetenv(n.c_str());
}

}  // namespace talus::core
