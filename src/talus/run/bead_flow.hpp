#pragma once
// A plain case's beads in and out: its [[insert]] and [[outlets]] as updaters, what they did
// for summary.json (every bead accounted for: initial + inserted = final + taken out), and the
// outlets' record files (outlet_K.csv).

#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include <toml++/toml.h>

#include "talus/config/case_file.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/insert/insertion.hpp"
#include "talus/insert/outlet.hpp"

namespace talus::run {

struct BeadFlow {
  std::vector<std::unique_ptr<insert::Insertion>> inserts;
  std::vector<std::unique_ptr<insert::Outlet>> outlets;
  std::vector<engine::Updater*> updaters;  // the insertions, then the outlets

  explicit BeadFlow(const config::Case& c);
  // Inserts what is due at the simulation's time before its first step (a count, mass or
  // fraction at start 0): an InputError when it does not fit, as at `talus check`.
  void start(engine::Simulation& sim);
  std::size_t inserted() const;
  std::size_t taken_out() const;
  // The outlets' records of every rank of a split run (Outlet::gather), before a checkpoint
  // and at the end.
  void gather(const engine::Simulation& sim);
  void save(core::ArchiveWriter& out) const;
  void restore(core::ArchiveReader& in);
};

// `insertion` (per [[insert]]: what was due and what went in per species, with a size
// distribution's classes against their shares) and `outlets` (per outlet: beads and mass per
// species, and the steady discharge rate, insert::steady_rate) into the summary; each
// outlet's records into outlet_K.csv (K from 1). A rate still owing beads after its stop (at
// the simulation's `time`) adds a warning.
// `insertion` alone, for the given insertions (a chute's inflow and [[insert]] entries).
void add_insertions(toml::table& summary, const config::Case& c,
                    std::span<const insert::Insertion* const> insertions, double time);
void add_bead_flow(toml::table& summary, const config::Case& c, const BeadFlow& flow, double time);
void write_outlet_files(const std::filesystem::path& dir, const config::Case& c,
                        const BeadFlow& flow);

}  // namespace talus::run
