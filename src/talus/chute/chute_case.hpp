#pragma once
// What a chute case asks for (PHYSICS.md sections 3 to 5): the chute, how it is filled, how
// the outflow is collected and where the flow is monitored.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "talus/contact/pair_table.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/insert/composition.hpp"
#include "talus/insert/insertion.hpp"
#include "talus/measure/small_rule.hpp"
#include "talus/state/species.hpp"

namespace talus::chute {

struct RoughnessSpec {
  double diameter = 0.0;  // m
  double coverage = 0.0;  // projected area of the spheres / wall area
  bool regular = false;   // a regular grid; else random positions
  std::uint16_t material = 0;
  std::uint16_t species = 0;
  std::uint64_t seed = 1;
};

struct FillSpec {
  enum class Mode { kFraction, kMass, kCount, kDepth };
  Mode mode = Mode::kFraction;
  double target = 0.0;  // fill fraction, kg, particles, or settled depth (m, periodic chutes)
  std::vector<insert::MixSpecies> mix;
  std::uint64_t seed = 1;
  bool settle = true;            // false: a periodic fill flows from its placed state
  double settle_time = 0.0;      // s; > 0: settle exactly this long
  double rest_speed = 0.005;     // m/s: settled when the RMS speed falls below this
  double max_settle_time = 1.0;  // s
  double tolerance = 0.02;       // |achieved - target| fill fraction accepted, else refill
  int max_attempts = 3;
};

struct InflowSpec {
  double position = 0.0;                // s of the inlet, m
  double rate = 0.0;                    // kg/s
  double duration = 0.0;                // s (or from mass)
  std::vector<insert::MixSpecies> mix;  // fraction = mass fraction
  std::uint64_t seed = 1;
};

struct CollectionSpec {
  enum class Method { kBallistic, kLayers };
  Method method = Method::kBallistic;
  int partitions = 3;
  double drop = 0.1;              // m below the exit lip, ballistic bin
  std::vector<double> walls;      // m from the lip, ballistic; empty: split the mass equally
  double empty_fraction = 0.005;  // the chute counts as empty below this share of the inserted
  bool stop_when_empty = true;    // false: run to end_time whatever (fixed-step benchmarks)
  // m; > 0: phi is the share of the volume in beads below this diameter, whatever their
  // species (a mixture with a size distribution needs it); 0: the smallest species' share.
  double cut_size = 0.0;
};

struct MonitorSpec {
  double position = 0.0;   // s of the slab centre, m
  double thickness = 0.0;  // m
  double interval = 0.0;   // s
};

struct ChuteCase {
  geometry::ChuteSpec chute;
  std::optional<RoughnessSpec> roughness;
  std::optional<FillSpec> fill;
  std::optional<InflowSpec> inflow;
  CollectionSpec collection;
  std::vector<MonitorSpec> monitors;
  std::uint16_t small_species = 0;  // the species phi counts (the smallest by volume)
  std::size_t small_mix = 0;        // its index in the fill's or inflow's species list
  // Which beads phi counts: small_species, or those below collection.cut_size (a mixture with
  // a size distribution).
  measure::SmallRule small;
  // Whether phi_bar and phi must be measured bead by bead (a cut size, or a size distribution
  // in the mixture), not from the species' counts.
  bool by_bead() const { return small.cut_diameter > 0.0; }
};

// A chute case as a run sees it: the engine's settings and materials, the species, the chute's
// own tables and how long the flow runs after the release. The case file's reader fills them
// (config::Case::chute_input); the run holds views of them.
struct ChuteInput {
  std::string_view file;  // the case file, named in messages
  const engine::Settings& settings;
  const contact::PairTable& table;
  std::span<const state::Species> species;
  const ChuteCase& chute;
  double end_time = 0.0;  // s
  // [[insert]] entries: their times count from the release, their regions in the chute frame.
  std::span<const insert::InsertSpec> inserts = {};
};

}  // namespace talus::chute
