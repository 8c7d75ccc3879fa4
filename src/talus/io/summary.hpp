#pragma once
// summary.json: the resolved case and what the run measured about itself.

#include <string>

#include <toml++/toml.h>

#include "talus/io/case_file.hpp"
#include "talus/sim/phase_timer.hpp"
#include "talus/sim/runner.hpp"

namespace talus::io {

struct RunFacts {
  sim::RunResult run;
  double simulated_time = 0.0;  // s
  int threads = 1;
  std::size_t final_particles = 0;
  std::size_t contacts_at_end = 0;
  std::size_t listed_pairs_at_end = 0;  // neighbour-list pairs: contacts plus the skin's
  double max_overlap_ratio = 0.0;
  std::size_t neighbor_builds = 0;
  sim::PhaseTimes phase_times;
};

toml::table make_summary(const Case& c, const RunFacts& facts);
std::string to_json(const toml::table& t);

}  // namespace talus::io
