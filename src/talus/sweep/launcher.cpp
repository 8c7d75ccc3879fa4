#include "talus/sweep/launcher.hpp"

#include <fmt/format.h>

#include <chrono>
#include <thread>

#include "talus/core/stop_signal.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::sweep {

namespace {

std::filesystem::path marks(const std::filesystem::path& out_dir, const core::Share& share) {
  return out_dir / ".ranks" / share.job;
}

// A shell word in single quotes.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void mark_share_done(const std::filesystem::path& out_dir, const core::Share& share) {
  std::filesystem::create_directories(marks(out_dir, share));
  io::write_file_atomically(marks(out_dir, share) / fmt::format("rank-{}", share.rank), "done\n");
}

bool wait_for_shares(const std::filesystem::path& out_dir, const core::Share& share) {
  const std::filesystem::path dir = marks(out_dir, share);
  for (;;) {
    int done = 0;
    for (int r = 0; r < share.ranks; ++r)
      done += std::filesystem::exists(dir / fmt::format("rank-{}", r));
    if (done == share.ranks) break;
    if (core::stop_requested()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  std::filesystem::remove(dir.parent_path(), ignored);  // only when no other launch's marks
  return true;
}

std::string slurm_script(const std::filesystem::path& talus, const std::filesystem::path& sweep,
                         const std::filesystem::path& out_dir, const std::string& name,
                         std::size_t points, int threads) {
  const std::string t = quoted(talus.string()), s = quoted(sweep.string()),
                    o = quoted(out_dir.string());
  return fmt::format(
      R"SH(#!/bin/bash
# The sweep {sweep} as a Slurm job array, written by `talus sweep --emit slurm`:
# one task per point ({points} points: talus sweep --point K runs the point's replicates),
# then one job, once every task has ended, that writes the tables and figures (--tables).
#
#   bash {script}        submits both with sbatch
#
# Slurm runs this file's body with SLURM_ARRAY_TASK_ID set, one task per point. A task that
# is cut off goes on from its checkpoints when it runs again; a finished run is skipped.
#SBATCH --job-name=talus-{name}
#SBATCH --array=0-{last}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task={threads}
#SBATCH --output={out}/slurm-%A_%a.log
set -euo pipefail
talus={t}
sweep={s}
out={o}
if [ -n "${{SLURM_ARRAY_TASK_ID:-}}" ]; then
  exec "$talus" sweep "$sweep" --out "$out" --quiet --jobs 1 \
    --threads "${{SLURM_CPUS_PER_TASK:-{threads}}}" --point "$SLURM_ARRAY_TASK_ID"
fi
job=$(sbatch --parsable "$0")
sbatch --parsable --dependency=afterany:"${{job%%;*}}" --job-name=talus-{name}-tables \
  --output="$out/slurm-tables.log" --wrap "$(printf '%q ' "$talus" sweep "$sweep" --out "$out" --tables)"
echo "submitted the array ${{job%%;*}} ({points} tasks) and its tables job"
)SH",
      fmt::arg("sweep", sweep.string()), fmt::arg("points", points),
      fmt::arg("script", (out_dir / "slurm.sh").string()), fmt::arg("name", name),
      fmt::arg("last", points == 0 ? 0 : points - 1), fmt::arg("threads", threads),
      fmt::arg("out", out_dir.string()), fmt::arg("t", t), fmt::arg("s", s), fmt::arg("o", o));
}

}  // namespace talus::sweep
