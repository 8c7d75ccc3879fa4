#pragma once
// PNG figures of a chute run, drawn by tools/plot_chute.py with Debian's python3-matplotlib.
// When Python or matplotlib is missing the figures are skipped with a notice; the run's
// data files are complete either way.

#include <filesystem>
#include <string>

namespace talus::run {

// Runs tools/<script> on a folder with /usr/bin/python3 and returns a one-line account: the
// figures written, or why there are none (the script exits 3 when matplotlib is missing).
std::string draw_figures(const std::string& script, const std::filesystem::path& dir);

inline std::string draw_chute_figures(const std::filesystem::path& out_dir) {
  return draw_figures("plot_chute.py", out_dir);
}

// The folder holding the plotting scripts: $TALUS_TOOLS_DIR, else the source tree's tools/.
std::filesystem::path tools_dir();

}  // namespace talus::run
