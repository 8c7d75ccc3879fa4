#pragma once
// summary.json: the resolved case and what the run measured about itself.

#include <string>

#include <toml++/toml.h>

#include "talus/io/case_file.hpp"
#include "talus/sim/runner.hpp"
#include "talus/sim/simulation.hpp"

namespace talus::io {

toml::table make_summary(const Case& c, const sim::Simulation& sim, const sim::RunResult& run,
                         int threads);
std::string to_json(const toml::table& t);

}  // namespace talus::io
