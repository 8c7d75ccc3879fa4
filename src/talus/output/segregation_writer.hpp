#pragma once
// Segregation and state over time (segregation.csv, energy.csv): every `interval` seconds, the
// mean height of each species' moving beads above the base (of a chute; else their mean z),
// the separation (the highest species' mean height less the lowest's), Lacey's mixing index of
// the species of interest on a grid of cubic cells, and the translational and rotational
// kinetic energy of the moving beads. Kept in memory (a row per sample) and written whole at
// the end; checkpointed with the rows.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "talus/core/vec3.hpp"
#include "talus/engine/observer.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::output {

struct SegregationSpec {
  double interval = 0.01;           // s between samples
  double cell = 0.0;                // m, the edge of Lacey's cells
  std::uint16_t focus = 0;          // the species Lacey's index is of (the smallest)
  std::vector<std::string> labels;  // per species, for the columns
  std::vector<char> moving;         // per species: not glued (glued ones get no column)
  // A bead's height above the base; empty: its z.
  std::function<double(const core::Vec3&)> height;
};

struct SegregationRow {
  double time = 0.0;
  std::vector<double> mean_height;  // per species; no data (NaN) when it has no moving bead
  double separation = 0.0;          // m
  double lacey = 0.0;
  double translational = 0.0;  // J
  double rotational = 0.0;     // J
};

class SegregationWriter : public engine::Observer {
 public:
  SegregationWriter(std::filesystem::path dir, SegregationSpec spec);
  std::string name() const override { return "segregation"; }
  // At an event (a chute's release): the series starts there, counted from it.
  void restart_at(double time) override;
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  const std::vector<SegregationRow>& rows() const { return rows_; }
  const std::vector<std::string>& labels() const { return spec_.labels; }
  const std::vector<char>& moving() const { return spec_.moving; }
  // The row of the simulation's state now (what observe records). In a split run every rank
  // must ask at the same step (the beads are gathered from every rank).
  SegregationRow sample(const engine::Simulation& sim) const;

 private:
  template <class Velocity, class Spin>
  SegregationRow row_of(const state::ParticleStore& p, double time, Velocity&& velocity,
                        Spin&& spin) const;
  std::filesystem::path dir_;
  SegregationSpec spec_;
  std::vector<SegregationRow> rows_;
};

}  // namespace talus::output
