#pragma once
// PNG figures of a chute run, drawn by tools/plot_chute.py with Debian's python3-matplotlib.
// When Python or matplotlib is missing the figures are skipped with a notice; the run's
// data files are complete either way.

#include <filesystem>
#include <string>

namespace talus::io {

// Returns a one-line account: the figures written, or why there are none.
std::string draw_chute_figures(const std::filesystem::path& out_dir);

// The folder holding the plotting scripts: $TALUS_TOOLS_DIR, else the source tree's tools/.
std::filesystem::path tools_dir();

}  // namespace talus::io
