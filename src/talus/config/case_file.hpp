#pragma once
// The case file: reading, validating and resolving a TOML description of a run.
// Everything a user can get wrong is caught here, before anything runs.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "talus/chute/chute_case.hpp"
#include "talus/config/outputs.hpp"
#include "talus/contact/pair_table.hpp"
#include "talus/engine/checkpoints.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/geometry/wall.hpp"
#include "talus/insert/insertion.hpp"
#include "talus/insert/outlet.hpp"
#include "talus/state/particle_store.hpp"
#include "talus/state/species.hpp"

namespace talus::config {

struct Case {
  std::string file;
  engine::Settings settings;
  double end_time = 0.0;  // s
  contact::PairTable table;
  std::vector<state::Species> species;
  std::vector<state::ParticleInit> particles;
  std::vector<geometry::Wall> walls;
  std::optional<chute::ChuteCase> chute;    // a chute case: [chute] and the tables around it
  std::vector<insert::InsertSpec> inserts;  // [[insert]], in order
  std::vector<insert::OutletSpec> outlets;  // [[outlets]], in order
  std::vector<Output> outputs;  // [output.NAME] tables, in the order of config/outputs.cpp
  engine::CheckpointSpec checkpoint;
  toml::table resolved;  // the case as run: overrides applied, defaults filled in
  std::vector<std::string> warnings;

  // The chute case as its run takes it (a view of this case; chute must be set).
  chute::ChuteInput chute_input() const {
    return {file, settings, table, species, *chute, end_time, inserts};
  }
};

// Reads `file`, applies the --set overrides in order, and validates. Throws InputError.
Case load_case(const std::string& file, const std::vector<std::string>& overrides = {});
// The same from text already in memory (`name` is used in messages).
Case parse_case(std::string_view text, const std::string& name,
                const std::vector<std::string>& overrides = {});

// Time-step quantities of each species (a material and diameter present in the case).
struct SpeciesTiming {
  std::string material;
  std::string label;  // as in the output columns ("glass_3mm_fixed")
  double diameter = 0.0;
  std::size_t count = 0;
  double rayleigh_time = 0.0;  // T_R, s
  double contact_time = 0.0;   // shortest Hertz contact duration at the typical speed, s
};

struct TimingReport {
  // m/s: the largest of 1 m/s, the fastest initial or inserted particle and the fastest moving
  // wall surface (geometry::fastest_speed). Impacts (normal approach speeds) in a chute flow are
  // far slower than its down-slope speed, so 1 m/s covers them.
  double typical_speed = 0.0;
  std::vector<SpeciesTiming> species;
};

TimingReport analyse_timing(const Case& c);

// A contact must span at least this many steps to be integrated at all; fewer is an error.
inline constexpr double kMinStepsPerContact = 5.0;
// Below this many a warning (PHYSICS.md section 1: a contact should span about 20 steps).
inline constexpr double kWarnStepsPerContact = 20.0;
// More steps than this is a warning.
inline constexpr double kWarnSteps = 1e12;
// dt above this fraction of the Rayleigh time is a warning.
inline constexpr double kWarnRayleighFraction = 0.2;

}  // namespace talus::config
