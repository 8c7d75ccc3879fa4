#pragma once
// Child processes that never outlive their parent: a run's figure script, a sweep's runs. A
// child killed with its parent (PR_SET_PDEATHSIG) leaves no orphan behind writing files or
// holding a core when the parent is killed, even by SIGKILL.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace talus::core {

// Starts argv[0] (a path) with arguments argv, its stdout and stderr into `output` (truncated;
// empty: this process's own). Returns its pid, or -1 when no process could be made; the
// child exits with status 127 when argv[0] cannot be run.
pid_t start_child(const std::vector<std::string>& argv, const std::filesystem::path& output = {});

}  // namespace talus::core
