#pragma once
// summary.json: the resolved case and what the run measured about itself.

#include <span>
#include <string>

#include <toml++/toml.h>

#include "talus/config/case_file.hpp"
#include "talus/engine/observer.hpp"
#include "talus/engine/phase_timer.hpp"
#include "talus/engine/runner.hpp"

namespace talus::run {

struct RunFacts {
  engine::RunResult run;
  double simulated_time = 0.0;  // s
  int threads = 1;
  std::size_t final_particles = 0;
  std::size_t contacts_at_end = 0;
  std::size_t listed_pairs_at_end = 0;  // neighbour-list pairs: contacts plus the skin's
  double max_overlap_ratio = 0.0;
  std::size_t neighbor_builds = 0;
  engine::PhaseTimes phase_times;
};

toml::table make_summary(const config::Case& c, const RunFacts& facts);
// What the writers measured, into the summary: with a segregation series, `segregation` (the
// last sample's time, mean height per species, separation and Lacey index) and `energy` (the
// last sample's kinetic energies, and whether their sum held its level over the last 20 % of
// the series: `steady`, with the relative change of its fitted line there).
void add_writer_summaries(toml::table& summary, std::span<engine::Observer* const> writers);
// The table as JSON, NaN and the infinities as null.
std::string to_json(const toml::table& t);

}  // namespace talus::run
