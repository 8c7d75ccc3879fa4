#pragma once
// Insertion of beads into a region ([[insert]] in a case file): a count, a mass or a solid
// volume fraction of the region all at once at a start time, or a mass flow rate between a
// start and a stop time. The mass is split between the species by their mass fractions and,
// within a species of a size distribution, between its size classes (SizeSampler), each kept
// within one bead of its share; the beads are placed at random, clear of every bead and
// active wall, with a given initial velocity.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "talus/core/rng.hpp"
#include "talus/engine/updater.hpp"
#include "talus/insert/random_fill.hpp"
#include "talus/insert/shape.hpp"
#include "talus/insert/size_distribution.hpp"

namespace talus::engine {
class Simulation;
}

namespace talus::insert {

struct InsertSpecies {
  std::uint16_t species = 0;  // the case's species index
  std::uint16_t material = 0;
  double density = 0.0;   // kg/m^3
  double fraction = 1.0;  // of the inserted mass
  SizeDistribution sizes = SizeDistribution::single(1.0);
};

struct InsertSpec {
  enum class Amount : std::uint8_t { kCount, kMass, kVolumeFraction, kRate };
  std::string key;  // where the case file gives it ("insert[0]"), for messages
  int line = 0;
  Shape region;
  Amount amount = Amount::kCount;
  double target = 0.0;  // beads, kg, solid fraction of the region's volume, or kg/s
  double start = 0.0;   // s: when a count, mass or fraction goes in; a rate's first batch
  double stop = std::numeric_limits<double>::infinity();  // s: a rate's end
  double interval = 0.01;                                 // s between a rate's batches
  core::Vec3 velocity;                                    // m/s, of every inserted bead
  std::vector<InsertSpecies> species;
  std::uint64_t seed = 1;
  int max_tries = 2000;  // random draws per bead before its place counts as full
  // m; > 0: the volume of the beads below this diameter is summed apart (Inserted::below_cut),
  // for a chute's small-bead share of a size distribution (collection.cut_size).
  double cut_size = 0.0;
  // The mass it is to insert in all: a rate's over its start to stop, a mass, or a volume
  // fraction's (fraction_mass); 0 for a count, which is of beads.
  double planned_mass() const;
  // The beads it is to insert: a count's, or about the planned mass's (expected_beads).
  double planned_beads() const;
  // The largest diameter of all the species: the placement grid's cell.
  double largest_diameter() const;
  // The solid mass a volume fraction of the region is: phi V / sum(f_k / rho_k).
  double fraction_mass() const;
  // The beads `mass` kg of the mixture makes: sum over the species of f_k M / (rho_k <V>_k),
  // <V>_k the mean bead volume of species k by number.
  double expected_beads(double mass) const;
};

// The number, mass and volume of the beads inserted of one species, and the volume of those
// below the cut size.
struct Inserted {
  std::size_t count = 0;
  double mass = 0.0;       // kg
  double volume = 0.0;     // m^3
  double below_cut = 0.0;  // m^3
};

class Insertion : public engine::Updater {
 public:
  explicit Insertion(InsertSpec spec);

  // Inserts what is due at the simulation's time. A count, mass or volume fraction that does
  // not fit is an InputError naming the [[insert]] entry (its beads are drawn first and placed
  // largest first); a rate's beads that find no place wait for the next batch.
  void update(engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  const InsertSpec& spec() const { return spec_; }
  const std::vector<Inserted>& inserted() const { return inserted_; }
  const std::vector<SizeSampler>& samplers() const { return samplers_; }
  // The mass due so far (a rate's, to the time of its next batch; all of a mass or fraction
  // once inserted; for a count, what was inserted).
  double due_mass() const { return due_; }
  // Whether everything due has gone in and nothing more will come.
  bool finished() const { return finished_; }

 private:
  // The region with its walls: where a bead may go now.
  Region region(const engine::Simulation& sim) const;
  // A split run's beads near the region, gathered from every rank (empty in one process,
  // whose own store is all of them).
  state::ParticleStore nearby(const engine::Simulation& sim) const;
  // The species furthest behind its share of the mass, of those not blocked that are still
  // owed half a bead or more of `due` kg in all; species.size() when none.
  std::size_t next_species(double due, const std::vector<char>& blocked);
  // Counts species k's next bead (SizeSampler::peek) as inserted.
  void take(std::size_t k);
  state::ParticleInit bead(std::size_t k, double diameter) const;
  void insert_once(engine::Simulation& sim);
  void insert_rate(engine::Simulation& sim);

  InsertSpec spec_;
  std::vector<SizeSampler> samplers_;
  std::vector<Inserted> inserted_;
  core::Rng rng_;
  double next_batch_ = 0.0;
  double due_ = 0.0;
  bool finished_ = false;
};

}  // namespace talus::insert
