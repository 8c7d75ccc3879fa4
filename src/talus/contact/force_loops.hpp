#pragma once
// The loops that apply the contact law to every listed contact and sum the forces and
// torques into the particles.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "talus/contact/pair_table.hpp"
#include "talus/geometry/wall.hpp"
#include "talus/neighbor/verlet_list.hpp"
#include "talus/neighbor/wall_candidates.hpp"
#include "talus/state/particle_store.hpp"

namespace talus::contact {

using core::Vec3;

// Below this many particles a loop runs on one thread: starting the team costs more.
inline constexpr std::size_t kParallelMin = 1024;

// A row of pair indices that keeps its room between steps (a std::vector resized down and up
// again would zero the room it regains every time).
struct ScratchRow {
  std::vector<std::uint32_t> data;
  std::size_t size = 0;
  void room(std::size_t n) {
    if (data.size() < n) data.resize(n);
  }
  void append_to(std::vector<std::uint32_t>& v) const {
    v.insert(v.end(), data.begin(), data.begin() + static_cast<std::ptrdiff_t>(size));
  }
};

// What a contact whose second particle lies beyond its block gives that particle, for the
// thread that sums it.
struct CrossResult {
  std::uint32_t j = 0;  // the second particle
  Vec3 force;           // on i (j gets minus it)
  Vec3 torque_j;
};

// One thread's share of the pair loop: the contacts owned by its block of particles, and the
// law's results for them. Aligned to a cache line, so that threads filling their shares do
// not share a line.
struct alignas(64) ContactShare {
  ScratchRow pair;   // per contact: the listed pair, in list order
  ScratchRow cross;  // the contacts (positions in `pair`) whose second particle is beyond the block
  // Their results, in the same order, one after the other: the thread that sums them reads
  // them from the other core as one stream, not scattered over the law's arrays.
  std::vector<CrossResult> cross_results;
  ScratchRow near;  // on a pass over every pair: the near pairs found
  // Per contact: the force on i, the torque on i, the torque on j, one array per component
  // (the law writes them a vector register at a time); room kept between steps.
  std::array<std::vector<double>, 9> law;
  double max_ratio = 0.0;
  // The work done (in the units of the cost model in force_loops.cpp), and how long the
  // thread took for it up to the barrier before the sums.
  std::size_t work = 0;
  double busy = 0.0;  // s
};

// The pair loop's working arrays. Each step first finds the touching pairs (a cheap pass
// over the list: with a skin of 1 mm only about one listed pair in five touches), then applies
// the contact law to those alone, in one dense loop of equal-cost iterations, then adds the
// results to the particles in contact order. The order of the contacts is the list's, and
// every particle's sum is made in that order (by blocks of particles, one per thread), so
// forces do not depend on the thread count. Each thread does all three for its own block of
// particles, in one parallel region: it reads and writes its own particles' lines, and no
// thread waits for a join between the passes.
//
// The first pass looks only at the near pairs, those listed pairs less than `near_skin` apart,
// found in a pass over all of them when some particle has moved half the near skin since,
// relative to the flow (neighbor::FlowDrift; the case runs' near skin is a fifth of the
// neighbour skin, engine::kNearSkinFraction).
// This gives exactly the contacts a pass over every pair would: see find_contacts.
struct PairBuffer {
  double near_skin = 0.0;  // m; 0: every pair at every step
  // Per listed pair: touching at the last pass, so its spring may be nonzero (a pair that
  // stops touching has its spring zeroed once, not on every step it stays apart).
  std::vector<std::uint8_t> touching;
  // The near pairs, in list order, and the positions they were found at.
  std::vector<std::uint32_t> near;
  std::vector<Vec3> near_at;
  bool near_fresh = false;
  neighbor::FlowDrift near_drift;    // since near_at (pair_forces' `spread`, `common`)
  std::vector<ContactShare> shares;  // per thread
  // The last pass's contacts, one run per share (list order, run after run); none before a
  // pass on the list as it is. Every other listed pair's spring is then zero. (Room kept: the
  // runs point into the shares.)
  std::vector<std::span<const std::uint32_t>> contacts;
  // Per block, and one past the last: the particle it starts at in the next call; and per
  // thread, its seconds per unit of work (a running average) and its speed.
  std::vector<std::size_t> next_start;
  std::vector<double> unit_cost, speed;
  // For a freshly built list of n pairs: every spring may be nonzero until the first pass,
  // and the near pairs are to be found.
  void reset(std::size_t n, double near_pair_skin) {
    near_skin = near_pair_skin;
    touching.assign(n, 1);
    near_fresh = false;
    near_drift.forget();
    contacts.clear();
  }
  // For the pairs left after the list lost some with their particles (VerletList::
  // remove_particles: `kept`, each remaining pair's index before, and `slot_after`, each
  // slot's new slot): their flags, near pairs and the last pass's contacts with their results,
  // which hold as they did, since no particle moved. The plan of blocks is forgotten.
  void remove(std::span<const std::uint32_t> kept, std::span<const std::uint32_t> slot_after);

  // The last pass's contacts (as the list names them now) in list order, with the force on
  // their first particle: f(pair index, force).
  template <class F>
  void for_each_contact(F&& f) const {
    for (std::size_t t = 0; t < contacts.size(); ++t) {
      const ContactShare& s = shares[t];
      for (std::size_t c = 0; c < s.pair.size; ++c)
        f(s.pair.data[c], Vec3{s.law[0][c], s.law[1][c], s.law[2][c]});
    }
  }
};

// The touching wall candidates, in candidate order, with what the law needs of each: its
// particle, overlap and normal (towards the wall). The law's second pass reads them in order,
// not scattered over the candidates.
struct WallContacts {
  std::vector<std::uint32_t> candidate, particle;
  std::vector<double> overlap;
  std::vector<Vec3> normal;
  std::size_t size = 0;
  void room(std::size_t n) {
    if (candidate.size() >= n) return;
    candidate.resize(n);
    particle.resize(n);
    overlap.resize(n);
    normal.resize(n);
  }
  void append(const WallContacts& o) {
    room(size + o.size);
    std::copy_n(o.candidate.begin(), o.size, candidate.begin() + static_cast<std::ptrdiff_t>(size));
    std::copy_n(o.particle.begin(), o.size, particle.begin() + static_cast<std::ptrdiff_t>(size));
    std::copy_n(o.overlap.begin(), o.size, overlap.begin() + static_cast<std::ptrdiff_t>(size));
    std::copy_n(o.normal.begin(), o.size, normal.begin() + static_cast<std::ptrdiff_t>(size));
    size += o.size;
  }
};

// One thread's share of the wall loop's first pass: the candidates it looks at, their
// positions and nearest points, the touching ones among them, the clear ones and their gaps;
// room kept between steps. Aligned to a cache line, as ContactShare.
struct alignas(64) WallShare {
  ScratchRow looked;
  ScratchRow clear;
  std::vector<double> gap;  // per clear one
  std::vector<Vec3> at;
  std::vector<std::uint32_t> primitive;  // of a wall of several
  std::vector<geometry::SurfacePoint> nearest;
  WallContacts touching;
};

// The wall loop's working arrays. Per wall candidate: where the sphere was last found clear
// of the wall, and by how much. Most candidates are within the skin but not touching, and a
// sphere that has moved less than its clearance since cannot touch yet, nor one that has moved
// along a plane or down a straight chute (geometry::DistanceBound): that costs one distance instead
// of the wall's nearest point. Then, as for pairs, the touching candidates in candidate
// order, the law applied to them in lanes, and the sums in candidate order.
struct WallBuffer {
  std::vector<Vec3> clear_at;
  std::vector<double> clearance;               // 0: look again at the next step
  std::vector<geometry::DistanceBound> bound;  // per wall
  // Per wall at the time of the pass: where it is (a moving wall's), and whether it moves then.
  std::vector<geometry::Pose> pose;
  std::vector<char> moving;
  double time = 0.0;
  WallContacts contacts;          // of every share, when there are several
  std::vector<Vec3> force;        // per contact, on its particle
  std::vector<Vec3> torque;       // per contact, when the law runs on a team
  std::vector<WallShare> shares;  // per thread
  // Scratch for one sphere's touching facets of one mesh (keep_genuine_contacts).
  std::vector<std::uint32_t> facet;
  std::vector<double> distance;
  std::vector<char> keep;
  // Where the last pass's contacts are: in `contacts` (joined from several shares) or in the
  // first share's `touching`; none before a pass on the candidates as they are.
  bool joined = false;
  bool have_contacts = false;
  // For a freshly built candidate list of n: look at every candidate.
  void reset(std::size_t n) {
    clear_at.resize(n);
    clearance.assign(n, 0.0);
    have_contacts = false;
  }
  // For the candidates left after the list lost some with their particles (WallCandidates::
  // remove_particles' `kept`, `slot_after` each slot's new slot): each keeps where and by how
  // much it was clear, and the last pass's contacts left keep their results, as they were,
  // since nothing moved.
  void remove(std::span<const std::uint32_t> kept, std::span<const std::uint32_t> slot_after);

  // The last pass's contacts, in candidate order (as the candidates are numbered now):
  // f(candidate, particle slot, unit normal towards the wall, overlap, force on the particle).
  template <class F>
  void for_each_contact(F&& f) const {
    if (!have_contacts) return;
    const WallContacts& c = joined ? contacts : shares[0].touching;
    for (std::size_t k = 0; k < c.size; ++k)
      f(c.candidate[k], c.particle[k], c.normal[k], c.overlap[k], force[k]);
  }
};

struct ContactStats {
  std::size_t contacts = 0;
  double max_overlap_ratio = 0.0;  // deepest overlap / smaller diameter
};

// Every particle's force and torque: its weight m g plus the forces between particles (the
// arrays are overwritten, not added to). xi is the pair history, parallel to the list's pairs; a
// pair that is not touching has its spring reset to zero (the contact opened). `shifts` are the
// periodic image shifts by image code (all zero without periodic axes). `buf` must be reset
// whenever the list is rebuilt. `spread` and `common`: how far any particle may have moved
// from `common` since the last call with this buffer (VerletList::drifted), which spares a
// pass over the particles to tell whether the near pairs are still good (infinity: unknown).
ContactStats pair_forces(state::ParticleStore& p, const neighbor::VerletList& list,
                         const contact::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                         double dt, Vec3 gravity, const std::array<Vec3, 27>* shifts = nullptr,
                         double spread = std::numeric_limits<double>::infinity(), Vec3 common = {});

// Forces between particles and walls; xi parallel to the candidates.
ContactStats wall_forces(state::ParticleStore& p, const neighbor::WallCandidates& cand,
                         const std::vector<geometry::Wall>& walls, const contact::PairTable& table,
                         std::span<Vec3> xi, WallBuffer& buf, double dt, double time);

}  // namespace talus::contact
