#pragma once
// A run's output folder: the files and folders Talus writes there (and only those: other
// files in it are the user's and are left alone), the rule that a fresh run does not write
// over an earlier run's results, and the record of the command line a run was started with,
// so that --resume goes on with the same --set options.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace talus::run {

// Whether `name` is one Talus writes into a run's folder (a result, the VTK series, the
// checkpoint folder, a figure, or one of their .part files).
bool is_talus_entry(const std::string& name);
// Those in `dir`, sorted by name.
std::vector<std::filesystem::path> talus_entries(const std::filesystem::path& dir);

// Before a fresh run into `dir`: an earlier run's results there are refused (core::InputError
// naming them, with what to do), or with `overwrite` removed, they and nothing else.
void clear_for_fresh_run(const std::filesystem::path& dir, bool overwrite);

// The command line of a run: its case file and --set options, in the order given.
struct RunRecord {
  std::string case_file;
  std::vector<std::string> sets;
};
// Kept as run.toml in the checkpoint folder `dir` (written atomically).
void write_run_record(const std::filesystem::path& dir, const RunRecord& record);
std::optional<RunRecord> read_run_record(const std::filesystem::path& dir);

// The --set options a resumed run applies: the recorded ones, less those whose key the new
// ones set again, then the new ones (so `--set simulation.end_time=2` runs on further).
std::vector<std::string> sets_for_resume(const std::vector<std::string>& recorded,
                                         const std::vector<std::string>& given);

}  // namespace talus::run
