#include "talus/run/results_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <sstream>
#include <string_view>

#include <toml++/toml.h>

#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::run {

namespace {

// What the writers of run/, chute/ and output/ and the figure script (tools/plot_chute.py)
// write into a run's folder.
constexpr std::array<std::string_view, 19> kNames = {
    "summary.json",    "summary.toml", "trajectory.csv", "particles.pvd",   "vtk",
    "checkpoint",      "bins.csv",     "exit.csv",       "discharge.csv",   "chute.vtp",
    "bins.png",        "monitors.png", "discharge.png",  "segregation.csv", "energy.csv",
    "segregation.png", "walls.pvd",    "walls.csv",      "sensors.csv"};

// Whether n is head + middle + tail, the middle of characters `allowed` accepts.
bool has_form(std::string_view n, std::string_view head, std::string_view tail,
              int (*allowed)(int)) {
  if (n.size() <= head.size() + tail.size() || !n.starts_with(head) || !n.ends_with(tail))
    return false;
  const std::string_view k = n.substr(head.size(), n.size() - head.size() - tail.size());
  return std::all_of(k.begin(), k.end(),
                     [&](char c) { return allowed(static_cast<unsigned char>(c)) != 0; });
}

int is_name_char(int c) { return std::isalnum(c) || c == '_' || c == '-'; }

// monitor_<k>.csv, outlet_<k>.csv, and fields_<name>.csv and .png ([[fields]] names).
bool is_per_output_file(std::string_view n) {
  return has_form(n, "monitor_", ".csv", [](int c) { return std::isdigit(c); }) ||
         has_form(n, "outlet_", ".csv", [](int c) { return std::isdigit(c); }) ||
         has_form(n, "fields_", ".csv", is_name_char) ||
         has_form(n, "fields_", ".png", is_name_char);
}

// The key of a --set option, KEY=VALUE, without the spaces around it.
std::string_view key_of(std::string_view set) {
  std::string_view k = set.substr(0, set.find('='));
  while (!k.empty() && std::isspace(static_cast<unsigned char>(k.front()))) k.remove_prefix(1);
  while (!k.empty() && std::isspace(static_cast<unsigned char>(k.back()))) k.remove_suffix(1);
  return k;
}

}  // namespace

bool is_talus_entry(const std::string& name) {
  std::string_view n = name;
  if (n.ends_with(".part")) n.remove_suffix(5);
  return std::find(kNames.begin(), kNames.end(), n) != kNames.end() || is_per_output_file(n);
}

std::vector<std::filesystem::path> talus_entries(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (is_talus_entry(e.path().filename().string())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

void clear_for_fresh_run(const std::filesystem::path& dir, bool overwrite) {
  const std::vector<std::filesystem::path> old = talus_entries(dir);
  if (old.empty()) return;
  if (!overwrite) {
    std::string names;
    for (std::size_t k = 0; k < std::min<std::size_t>(old.size(), 3); ++k)
      names += (k ? ", " : "") + old[k].filename().string();
    if (old.size() > 3) names += fmt::format(" and {} more", old.size() - 3);
    throw core::InputError(
        "--out", 0,
        fmt::format("{} holds the results of an earlier run ({}): give --overwrite to replace "
                    "them, --resume {} to go on with that run, or another --out",
                    dir.string(), names, dir.string()));
  }
  for (const auto& p : old) std::filesystem::remove_all(p);
}

void write_run_record(const std::filesystem::path& dir, const RunRecord& record) {
  toml::array sets;
  for (const std::string& s : record.sets) sets.push_back(s);
  const toml::table t{{"case", record.case_file}, {"set", sets}};
  std::ostringstream o;
  o << "# The command line this run was started with: --resume applies the same --set options.\n"
    << t << "\n";
  std::filesystem::create_directories(dir);
  io::write_file_atomically(dir / "run.toml", o.str());
}

std::optional<RunRecord> read_run_record(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "run.toml";
  if (!std::filesystem::exists(file)) return std::nullopt;
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw core::InputError("--resume", 0,
                           fmt::format("{} is damaged: {}", file.string(), e.description()));
  }
  RunRecord r;
  r.case_file = t["case"].value_or(std::string());
  if (const toml::array* sets = t["set"].as_array()) {
    for (const toml::node& s : *sets) {
      if (const auto v = s.value<std::string>()) r.sets.push_back(*v);
    }
  }
  return r;
}

std::vector<std::string> sets_for_resume(const std::vector<std::string>& recorded,
                                         const std::vector<std::string>& given) {
  std::vector<std::string> out;
  for (const std::string& s : recorded) {
    const bool again = std::any_of(given.begin(), given.end(),
                                   [&](const std::string& g) { return key_of(g) == key_of(s); });
    if (!again) out.push_back(s);
  }
  out.insert(out.end(), given.begin(), given.end());
  return out;
}

}  // namespace talus::run
