#pragma once
// The files of a chute run: bins.csv, exit.csv, discharge.csv (none for a periodic chute, which
// has no exit), one monitor_K.csv per monitor, chute.vtp (the geometry, for ParaView beside the
// particles) and the summary's chute part.

#include <filesystem>
#include <string>

#include <toml++/toml.h>

#include "talus/chute/chute_case.hpp"
#include "talus/chute/chute_run.hpp"

namespace talus::chute {

// Short names of the species for column headers, such as "glass_2mm".
std::vector<std::string> species_labels(const ChuteInput& c);
// Per species, whether its beads move (glued ones get no count or velocity columns).
std::vector<char> moving_species(const ChuteInput& c);

void write_chute_files(const std::filesystem::path& dir, const ChuteInput& c, const ChuteResult& r);
void write_exit_files(const std::filesystem::path& dir, const std::vector<std::string>& labels,
                      const std::vector<char>& moving, const ChuteResult& r);
void write_monitor_files(const std::filesystem::path& dir, const std::vector<std::string>& labels,
                         const std::vector<char>& moving, const ChuteResult& r);

// The chute's summary: segregation_intensity, bins, fill, particles, and both bin methods (a
// periodic chute's: fill and particles).
toml::table chute_summary(const ChuteInput& c, const ChuteResult& r);

// Triangulated chute wall for display (the simulation uses the exact surface).
std::string chute_vtp(const geometry::Chute& chute, int sections = 130);

}  // namespace talus::chute

namespace talus::chute {

// The closing table of a chute run, from its summary: fill, bins of both methods, S, and
// the particle accounting.
std::string chute_report(const toml::table& summary);

}  // namespace talus::chute
