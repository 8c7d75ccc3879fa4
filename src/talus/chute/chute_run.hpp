#pragma once
// The paper's experiment end to end (PHYSICS.md sections 3 to 5): build the chute, fill the
// reservoir behind the gate and let it settle (or feed an inflow), open the gate at t = 0,
// record every particle that leaves, and stop when the chute is empty or at the end time.

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "talus/chute/chute_case.hpp"
#include "talus/chute/collection.hpp"
#include "talus/chute/exit_removal.hpp"
#include "talus/chute/flow_regime.hpp"
#include "talus/chute/section_monitor.hpp"
#include "talus/engine/runner.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/geometry/chute.hpp"

namespace talus::chute {

struct FillReport {
  std::optional<double> target_fraction;
  std::optional<double> target_depth;  // m, a periodic fill's
  double achieved_fraction = 0.0;      // 0 for a flat section, which has no depth
  double achieved_depth = 0.0;  // m: at the gate, or the bed's mean surface in a periodic chute
  double mass = 0.0;            // kg
  std::size_t count = 0;
  int attempts = 0;
  double settle_time = 0.0;  // s of settling before the release
  bool settled = false;      // the rest criterion was met (or a fixed time was asked for)
  double phi_bar = 0.0;      // the mixture's small-particle volume fraction as inserted
  double volume = 0.0;       // m^3, solid
};

struct Accounting {
  std::size_t inserted = 0;
  std::size_t in_chute = 0;
  std::size_t collected = 0;
  std::size_t escaped = 0;
  std::size_t escaped_through_wall = 0;
  std::size_t escaped_over_rim = 0;
  std::size_t escaped_behind_upper_end = 0;
  std::size_t roughness_spheres = 0;
  bool balanced() const { return inserted == in_chute + collected + escaped; }
};

struct ChuteResult {
  engine::RunResult settle;
  engine::RunResult flow;
  double release_time = 0.0;  // simulation time of t = 0
  double flow_time = 0.0;     // s from release to the end
  bool emptied = false;       // ended because the chute emptied
  bool interrupted = false;   // stopped by SIGINT or SIGTERM: partial results
  FillReport fill;
  double inflow_mass = 0.0;
  std::size_t inflow_count = 0;
  // The insertions during the flow: the inflow (first, "inflow") and the [[insert]] entries.
  std::vector<std::shared_ptr<const insert::Insertion>> feeds;
  // The small beads' share of the volume of everything inserted (the fill and the feeds): the
  // phi_bar the bins' S is measured against.
  double phi_bar = 0.0;
  std::vector<chute::ExitRecord> records;
  std::vector<chute::Escape> escapes;
  std::vector<chute::SectionMonitor> monitors;
  std::vector<chute::FlowRegime> regimes;  // at the midpoint and the exit, or of the bed
  // A periodic bed's three layers: once the flow has run 1 m (the paper's chute, near
  // enough), and over the last fifth of the run.
  chute::LayerSplit layers_after_1m, layers_steady;
  chute::Collection layers;
  chute::Collection ballistic;
  Accounting particles;
  double max_overlap_ratio = 0.0;
  std::size_t contacts_at_end = 0;
  engine::PhaseTimes phase_times;  // rank 0's in a split run
  std::size_t neighbor_builds = 0;
  std::optional<engine::SplitReport> ranks;  // a split run's
};

struct ChuteRunOptions {
  std::span<engine::Observer* const> observers;  // writers: see every step of both phases
  bool progress = false;
  engine::Checkpoints* checkpoint = nullptr;  // writes checkpoints (none when null)
  // A checkpoint's state to go on from (see Checkpointer); restoring throws ArchiveError,
  // before any step, when it does not fit the case.
  const std::string* resume_state = nullptr;
  // Splits each fill, once placed, over these ranks (engine/domain.hpp); every rank runs the
  // same case and gets the same result. One process when null.
  core::Comm* comm = nullptr;
};

// Throws InputError when the fill cannot be placed (it does not fit behind the gate).
ChuteResult run_chute(const ChuteInput& c, const ChuteRunOptions& options);

// The chute with its roughness and the fill as the run's first attempt places it (the same
// counts, in `counts` per species of the mixture, the same positions), not yet settled.
// Throws InputError when the fill does not fit behind the gate.
engine::Simulation first_fill(const ChuteInput& c, std::vector<std::size_t>& counts);

// The volume of a bed filled to fraction f at the gate with a level (horizontal) free
// surface, held by the gate on the inclined base (m^3, bulk, not solid).
double bed_volume(const geometry::Chute& chute, double fraction);
// The solid volume a periodic fill of depth (or fraction) mode aims at: a bed of that depth
// at a packing of 0.58 over the period, less the roughness spheres above the wall it covers
// (m^3).
double periodic_fill_volume(const ChuteCase& cc);

}  // namespace talus::chute
