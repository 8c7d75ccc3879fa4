#include "talus/run/figures.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <vector>

extern char** environ;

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
  std::vector<std::string> args = {python.string(), script.string(), out_dir.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    return "figures skipped: could not start python3";
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return fmt::format("figures in {}", out_dir.string());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3)
    return "figures skipped: python3-matplotlib is not installed (apt-get install "
           "python3-matplotlib)";
  return fmt::format("figures failed: see the message of tools/{} above", script_name);
}

}  // namespace talus::run
