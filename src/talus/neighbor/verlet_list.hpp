#pragma once
// Verlet neighbour list with a skin, built from a cell grid in O(N).
//
// Pairs (i, j) with |x_i - x_j| < R_i + R_j + skin are listed once, i < j (two fixed
// particles never), in compressed rows: the partners of i are second[first[i] .. first[i+1]),
// in ascending order, and owner[k] is the row of pair k. The list is the same for any thread
// count. It stays valid until some particle has moved more than half the skin since the build.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "talus/core/vec3_quads.hpp"
#include "talus/neighbor/cell_grid.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::neighbor {

// A bound on how far any particle has moved since some reference positions: the sum over
// the steps since of a bound on the largest step (Simulation::step: the drift's spread about
// its common velocity and that velocity, both times dt). While it is well under a limit, no
// particle can be beyond it, and the exact test (moved_beyond, a pass over all particles) is not
// needed; its answer decides once the bound comes near. "Well under" is 0.9 of the limit: the
// positions' rounding adds at most an ulp of a coordinate a step, which for coordinates
// within 1000 m would take 10^8 steps to fill the tenth left of a 0.1 mm limit.
// The bound starts unknown (infinite), as after anything that moves particles otherwise.
class DriftBound {
 public:
  void reset(double moved = 0.0) { moved_ = moved; }  // at the reference positions, or this far
  void forget() { moved_ = std::numeric_limits<double>::infinity(); }
  void add(double step) { moved_ += step; }
  bool surely_within(double limit) const { return moved_ <= 0.9 * limit; }
  double value() const { return moved_; }

 private:
  double moved_ = std::numeric_limits<double>::infinity();
};

// How far particles have moved from reference positions about one common displacement u that
// follows the flow: a set of pairs found at the reference positions, each nearer than some gap
// or not, holds while every particle is within half the gap of where u took it (for any u:
// |d_i - d_j| <= |d_i - u| + |d_j - u|), and a flowing pile moves far as a whole. The
// displacements are computed only when a bound, the sum over the steps of the largest
// distance from the step's common displacement, comes near the limit; u is then the better of
// the drifts' and the centre of the displacements' bounding box, and the bound starts again
// from the spread found.
class FlowDrift {
 public:
  // At the reference positions (zero), or unknown (after anything else moved the particles).
  void reset() { set(0.0, {}); }
  void forget() { set(std::numeric_limits<double>::infinity(), {}); }
  // A drift step: every particle moved at most `spread` from `common`, the displacement of one
  // at the velocity the step's spread was measured about.
  void drifted(double spread, state::Vec3 common) {
    bound_.add(spread);
    common_ += common;
  }
  // Whether some particle may be farther than `limit` from ref + u (x and ref of one size).
  bool beyond(const std::vector<state::Vec3>& x, const std::vector<state::Vec3>& ref, double limit);
  // For a checkpoint: the bound and the common displacement.
  double bound() const { return bound_.value(); }
  state::Vec3 common() const { return common_; }
  void set(double bound, state::Vec3 common) {
    bound_.reset(bound);
    common_ = common;
  }

 private:
  DriftBound bound_;
  state::Vec3 common_;
};

// Below this many particles the list is built on one thread.
inline constexpr std::size_t kParallelBuildMin = 4096;

class VerletList {
 public:
  // The rows of particles [0, rows) (all of them by default); the others are partners only:
  // a split run's ghosts, whose pairs with each other no rank needs (their owners have them).
  void build(const state::ParticleStore& p, double skin, const PeriodicBox& box = {},
             std::size_t rows = kAllRows);
  static constexpr std::size_t kAllRows = ~std::size_t{0};
  // Whether some pair may have come closer by half the skin or more since the build: some
  // particle may be farther than that from where the flow's common displacement took it
  // (FlowDrift).
  bool needs_rebuild(const state::ParticleStore& p);
  // For particles removed (state::ParticleStore::slots_after_removal: each slot's new slot):
  // drops their rows and pairs and renumbers the rest. The list is then the one a build from
  // the same positions would make of the particles left, in the same order, and holds as long
  // as it would have. `kept`: per pair left, its index before, for the arrays parallel to
  // the pairs.
  void remove_particles(std::span<const std::uint32_t> slot_after,
                        std::vector<std::uint32_t>& kept);
  // A drift step: every particle moved at most `spread` from `common`, the displacement of
  // one at the velocity the step's spread was measured about.
  void drifted(double spread, state::Vec3 common) { drift_.drifted(spread, common); }
  // The drift since the build, for a checkpoint: the bound, and the common displacement.
  double drift_bound() const { return drift_.bound(); }
  state::Vec3 common_drift() const { return drift_.common(); }
  void set_drift(double bound, state::Vec3 common) { drift_.set(bound, common); }
  // The largest pair cut-off, 2 R_max + skin: the width of the grid's cells. Particles put in
  // the cell order of a grid of this width (CellGrid::items) are searched on half the stencil.
  static double cutoff(const state::ParticleStore& p, double skin);

  std::size_t pair_count() const { return second.size(); }

  std::vector<std::uint32_t> first;   // size N + 1
  std::vector<std::uint32_t> second;  // partner j of each pair
  std::vector<std::uint32_t> owner;   // per pair: its first particle i (the row)
  std::vector<std::uint8_t> image;    // per pair: the image shift of j (PeriodicBox code)

  std::size_t builds() const { return builds_; }
  void set_builds(std::size_t n) { builds_ = n; }
  // The positions the list was built from (what needs_rebuild measures against).
  const std::vector<state::Vec3>& positions_at_build() const { return x_at_build_; }

 private:
  double skin_ = 0.0;
  std::vector<state::Vec3> x_at_build_;
  FlowDrift drift_;  // since the build
  CellGrid grid_;
  // One thread's buffers, a cache line to themselves: the vectors' ends move at every row,
  // and two threads writing one line would pass it back and forth between their cores.
  struct alignas(64) Rows {
    std::vector<std::uint64_t> found;  // one row's partners, (j << 8) | image
    std::vector<std::uint64_t> out;    // the thread's block of rows
  };
  std::vector<Rows> rows_;  // per thread
  std::size_t builds_ = 0;
};

// The runs of `kept`, the entries left of a list after a removal (remove_particles: entry q
// was entry kept[q] before, kept increasing), in order: f(to, from, length) for each stretch
// of entries that stayed together. A removal drops a few entries of thousands, so the runs
// are found by bisection: kept[q] - q, the count of entries dropped below kept[q], steps up
// only where a run ends.
template <class F>
void for_each_kept_run(std::span<const std::uint32_t> kept, F&& f) {
  const std::uint32_t* const first = kept.data();
  for (std::size_t q = 0; q < kept.size();) {
    const std::size_t shift = kept[q] - q;
    const std::uint32_t* const end = std::partition_point(
        first + q, first + kept.size(),
        [&](const std::uint32_t& k) { return k - static_cast<std::size_t>(&k - first) == shift; });
    const auto length = static_cast<std::size_t>(end - first) - q;
    f(q, q + shift, length);
    q += length;
  }
}

// a[q] = a[kept[q]] for each q: an array parallel to a list's pairs or candidates, after the
// list lost some of them (a few block moves, not a copy entry by entry).
template <class T>
void keep_entries(std::vector<T>& a, std::span<const std::uint32_t> kept) {
  for_each_kept_run(kept, [&a](std::size_t to, std::size_t from, std::size_t length) {
    const auto src = a.begin() + static_cast<std::ptrdiff_t>(from);
    // to <= from: a copy forward never overwrites what it is still to read.
    if (to != from)
      std::copy(src, src + static_cast<std::ptrdiff_t>(length),
                a.begin() + static_cast<std::ptrdiff_t>(to));
  });
  a.resize(kept.size());
}

// The figures of the displacements x[i] - ref[i] about `centre` (x and ref of the same
// size): one pass, four particles at a time, on all threads when there are many.
core::Spread displacements(std::span<const state::Vec3> x, std::span<const state::Vec3> ref,
                           const state::Vec3& centre);

// Whether some x[i] is farther than `limit` from ref[i] (x and ref of the same size).
inline bool moved_beyond(std::span<const state::Vec3> x, std::span<const state::Vec3> ref,
                         double limit) {
  return displacements(x, ref, {}).spread2 > limit * limit;
}

}  // namespace talus::neighbor
