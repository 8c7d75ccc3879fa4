#include "talus/run/figures.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>

#include "talus/core/child_process.hpp"

namespace talus::run {

std::filesystem::path tools_dir() {
  if (const char* env = std::getenv("TALUS_TOOLS_DIR")) return env;
  return TALUS_TOOLS_DIR;
}

std::string draw_figures(const std::string& script_name, const std::filesystem::path& out_dir) {
  const std::filesystem::path python = "/usr/bin/python3";
  const std::filesystem::path script = tools_dir() / script_name;
  if (!std::filesystem::exists(python)) return "figures skipped: /usr/bin/python3 is not installed";
  if (!std::filesystem::exists(script))
    return fmt::format("figures skipped: {} not found", script.string());
  // A child that dies with the run: a run killed while it draws leaves no plotter behind.
  const pid_t pid = core::start_child({python.string(), script.string(), out_dir.string()});
  if (pid < 0) return "figures skipped: could not start python3";
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return fmt::format("figures in {}", out_dir.string());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3)
    return "figures skipped: python3-matplotlib is not installed (apt-get install "
           "python3-matplotlib)";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 4)
    return "figures skipped: the runs are not chute runs, and have no bins, S or monitors to draw";
  return fmt::format("figures failed: see the message of tools/{} above", script_name);
}

}  // namespace talus::run
