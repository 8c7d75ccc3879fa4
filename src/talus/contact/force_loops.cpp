#include "talus/contact/force_loops.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include <omp.h>

#include "talus/contact/mixing.hpp"
#include "talus/contact/models.hpp"
#include "talus/core/parallel.hpp"
#include "talus/core/vector_clones.hpp"

namespace talus::contact {

namespace {

// How many doubles a model's Params hold (they hold nothing else).
template <class M>
inline constexpr std::size_t kParamCount = sizeof(typename M::Params) / sizeof(double);

// The pair loop, compiled once with and once without periodic image shifts, chosen once per
// call (never per contact).
template <bool kPeriodic>
Vec3 separation(const state::ParticleStore& p, const neighbor::VerletList& list, std::uint32_t i,
                std::uint32_t k, const std::array<Vec3, 27>* shifts) {
  Vec3 d = p.x[list.second[k]] - p.x[i];
  if constexpr (kPeriodic) d += (*shifts)[list.image[k]];
  return d;
}

// Whether some particle has moved more than `limit` relative to the flow since the near pairs
// were found (or they never were, or the particles changed).
bool near_pairs_stale(const state::ParticleStore& p, PairBuffer& buf, double limit) {
  if (!buf.near_fresh || buf.near_at.size() != p.size()) return true;
  return buf.near_drift.beyond(p.x, buf.near_at, limit);
}

// A thread's work in the pair loop, in units of a near pair scanned in pass 1: a contact in
// passes 2 and 3 costs about three of them (the planning of the blocks only needs the ratio
// roughly; bench/README.md has the measurement).
constexpr std::size_t kContactWeight = 3;

// Pass 1, over the pairs owned by particles [lo, hi): the touching ones, in list order, into
// the thread's share. One flat loop, with no branch on the outcome (which is as good as random,
// and mispredicted would cost more than the test itself): each pair is written at the end of
// the found ones, and the count advances only if it touches. The arrays are read through
// local pointers: the byte-sized `touching` store may alias anything, and would otherwise
// make the compiler reload every address.
//
// kAll: over every listed pair, also finding the near pairs (gap under buf.near_skin, in
// list order) into the share. Otherwise over the near pairs only: a listed pair that was not
// near cannot touch before some particle has moved half the near skin, and then pair_loop
// looks at all of them again. A pair that is not looked at is not touching, and its spring
// was zeroed when it was last looked at, so the contacts and springs are exactly those of a
// pass over every pair.
//
// kLast: the block is the last (or only) one, whose contacts reach no later block: no
// `cross` list to keep (on one thread, the only block, it would be work for nothing).
template <class M, bool kPeriodic, bool kAll, bool kLast>
void find_contacts(const state::ParticleStore& p, const neighbor::VerletList& list,
                   std::span<Vec3> xi, PairBuffer& buf, const std::array<Vec3, 27>* shifts,
                   std::size_t lo, std::size_t hi, ContactShare& share) {
  const std::uint32_t* const owner = list.owner.data();
  const std::uint32_t* const near = buf.near.data();
  // The pairs owned by [lo, hi): a range of the list, or of the near pairs (in list order).
  std::size_t begin = list.first[lo], end = list.first[hi];
  if constexpr (!kAll) {
    auto before = [&](std::size_t row) {
      return static_cast<std::size_t>(
          std::partition_point(buf.near.begin(), buf.near.end(),
                               [&](std::uint32_t k) { return owner[k] < row; }) -
          buf.near.begin());
    };
    begin = before(lo);
    end = before(hi);
  }
  // Room for every pair to touch (or be near), and one more write.
  share.pair.room(end - begin + 1);
  share.cross.room(end - begin + 1);
  if constexpr (kAll) share.near.room(end - begin + 1);
  std::uint32_t* const pair_out = share.pair.data.data();
  std::uint32_t* const cross_out = share.cross.data.data();
  std::uint32_t* const near_pair_out = share.near.data.data();
  const Vec3* const x = p.x.data();
  const double* const radius = p.radius.data();
  const std::uint32_t* const second = list.second.data();
  const std::uint8_t* const image = list.image.data();
  std::uint8_t* const touching = buf.touching.data();
  Vec3* const spring = xi.data();
  const double near_skin = buf.near_skin;
  const auto last = static_cast<std::uint32_t>(hi);
  std::size_t found = 0, crossing = 0, near_found = 0;
  for (std::size_t e = begin; e < end; ++e) {
    const std::uint32_t k = kAll ? static_cast<std::uint32_t>(e) : near[e];
    const std::uint32_t i = owner[k], j = second[k];
    Vec3 d = x[j] - x[i];
    if constexpr (kPeriodic) d += (*shifts)[image[k]];
    const double cut = M::touch_distance(radius[i] + radius[j]);
    const double d2 = core::norm2(d);
    const std::uint8_t touch = d2 < cut * cut;
    if constexpr (!kLast) {
      cross_out[crossing] = static_cast<std::uint32_t>(found);
      crossing += touch & (j >= last);
    }
    pair_out[found] = k;
    found += touch;
    if constexpr (kAll) {
      near_pair_out[near_found] = k;
      near_found += d2 < (cut + near_skin) * (cut + near_skin);
    }
    if (touching[k] > touch) spring[k] = {};  // the contact opened (rare: predicted)
    touching[k] = touch;
  }
  share.pair.size = found;
  share.cross.size = crossing;
  share.work = (end - begin) + kContactWeight * found;
  share.near.size = near_found;
}

// Up to kSize contacts' inputs to the law, gathered from the particles by slot, one array
// per quantity, so that the law runs over them as one loop in vector registers: the compiler
// will not vectorise a loop that fetches each partner's state through the list.
template <class M>
struct Lanes {
  static constexpr std::size_t kSize = 32;
  double dx[kSize], dy[kSize], dz[kSize];  // x_j - x_i, with the image shift
  double vx[kSize], vy[kSize], vz[kSize];  // v_i - v_j
  double wix[kSize], wiy[kSize], wiz[kSize];
  double wjx[kSize], wjy[kSize], wjz[kSize];
  double ri[kSize], rj[kSize];
  double inv_mass[kSize];                  // 1/m_i + 1/m_j
  double params[kParamCount<M>][kSize];    // the model's parameters, one column each
  double sx[kSize], sy[kSize], sz[kSize];  // the spring, updated in place
  double ratio[kSize];                     // out: overlap / smaller diameter
};

// Where the law's results for a run of contacts go: the buffer's columns at its first one.
struct LawOut {
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict fz;
  double* __restrict tix;
  double* __restrict tiy;
  double* __restrict tiz;
  double* __restrict tjx;
  double* __restrict tjy;
  double* __restrict tjz;
};

// A lane's parameters, put in by the gather when they are not all the same, and taken out by
// the law. A model's Params are doubles only (contact/models.hpp), so they go as an array.

template <class L, class P>
void set_lane_params(L& b, std::size_t l, const P& c) {
  const auto a = std::bit_cast<std::array<double, sizeof(P) / sizeof(double)>>(c);
  for (std::size_t q = 0; q < a.size(); ++q) b.params[q][l] = a[q];
}

template <class P, class L>
[[gnu::always_inline]] inline P lane_params(const L& b, std::size_t l) {
  std::array<double, sizeof(P) / sizeof(double)> a;
  for (std::size_t q = 0; q < a.size(); ++q) a[q] = b.params[q][l];
  return std::bit_cast<P>(a);
}

// The parameters every contact has when the table holds one material (the usual case, in
// which the gathers need not copy them into each lane); else null.
template <class M>
const typename M::Params* only_params(const contact::PairTable& table) {
  return table.materials().size() == 1 ? &table.params<M>(0, 0) : nullptr;
}

// Lane l of three component arrays, from a vector.
void put(double* x, double* y, double* z, std::size_t l, const Vec3& a) {
  x[l] = a.x;
  y[l] = a.y;
  z[l] = a.z;
}

// The law of model M on lanes [0, m) of a run of pair or wall contacts: kinematics(l) gives a
// lane's contact, emit(l, kin, force) takes its result, and its spring is updated in place.
// kSame: every lane has the parameters `same` (one material pair in the whole table, the
// usual case), which the gather then need not copy into each lane. kRolling false: no lane
// has rolling friction (the default), and no lane works out its zero rolling torque.
template <class M, bool kSame, bool kRolling, class L, class Kin, class Emit>
[[gnu::always_inline]] inline void law_over_lanes(L& b, std::size_t m, double dt,
                                                  const typename M::Params& same, Kin&& kinematics,
                                                  Emit&& emit) {
  // A copy outside the loop: an aggregate copied inside it keeps the loop from vectorising.
  const typename M::Params shared = same;
  TALUS_IVDEP
  for (std::size_t l = 0; l < m; ++l) {
    const Kinematics kin = kinematics(l);
    Vec3 xi{b.sx[l], b.sy[l], b.sz[l]};
    if constexpr (kSame)
      emit(l, kin, M::template force<kRolling>(shared, kin, dt, xi));
    else
      emit(l, kin, M::template force<kRolling>(lane_params<typename M::Params>(b, l), kin, dt, xi));
    put(b.sx, b.sy, b.sz, l, xi);
  }
}

template <class M, bool kSame, bool kRolling>
[[gnu::always_inline]] inline void law_loop(Lanes<M>& b, std::size_t m, double dt,
                                            const LawOut& out, const typename M::Params& same) {
  const auto kinematics = [&b](std::size_t l) {
    const Vec3 d{b.dx[l], b.dy[l], b.dz[l]};
    const Vec3 wi{b.wix[l], b.wiy[l], b.wiz[l]};
    const Vec3 wj{b.wjx[l], b.wjy[l], b.wjz[l]};
    const double ri = b.ri[l], rj = b.rj[l];
    const double dist = core::norm(d);
    Kinematics kin;
    kin.overlap = ri + rj - dist;
    kin.normal = d / dist;
    kin.v_rel = {b.vx[l], b.vy[l], b.vz[l]};
    kin.w_lever = wi * ri + wj * rj;
    kin.w_rel = wi - wj;
    kin.r_eff = harmonic(ri, rj);
    kin.m_eff = 1.0 / b.inv_mass[l];  // a fixed particle has 1/m = 0, like a wall
    return kin;
  };
  const auto emit = [&b, &out](std::size_t l, const Kinematics& kin, const ContactForce& f) {
    const double ri = b.ri[l], rj = b.rj[l];
    const Vec3 ti = f.n_cross_ft * ri + f.rolling_torque;
    const Vec3 tj = f.n_cross_ft * rj - f.rolling_torque;
    put(out.fx, out.fy, out.fz, l, f.force);
    put(out.tix, out.tiy, out.tiz, l, ti);
    put(out.tjx, out.tjy, out.tjz, l, tj);
    b.ratio[l] = kin.overlap / (2.0 * std::min(ri, rj));
  };
  law_over_lanes<M, kSame, kRolling>(b, m, dt, same, kinematics, emit);
}

// The law on lanes [0, m), compiled for each vector width (core/vector_clones.hpp). Each
// lane computes exactly what M::force() computes for that contact on its own.
template <class M>
TALUS_VECTOR_CLONES void law_on_lanes(Lanes<M>& b, std::size_t m, double dt, const LawOut& out,
                                      const typename M::Params* same) {
  if (same && !M::rolls(*same))
    law_loop<M, true, false>(b, m, dt, out, *same);
  else if (same)
    law_loop<M, true, true>(b, m, dt, out, *same);
  else
    law_loop<M, false, true>(b, m, dt, out, {});
}

// The same for wall contacts: a wall is a partner of infinite radius and mass (PHYSICS.md
// section 1), so the kinematics are the sphere's own, less the wall's velocity at the contact
// point and its spin where it moves.
template <class M>
struct WallLanes {
  static constexpr std::size_t kSize = 32;
  double nx[kSize], ny[kSize], nz[kSize];  // unit normal from the sphere towards the wall
  double overlap[kSize];
  double vx[kSize], vy[kSize], vz[kSize];
  double wx[kSize], wy[kSize], wz[kSize];
  double ox[kSize], oy[kSize], oz[kSize];  // the wall's angular velocity (a turning wall's)
  double r[kSize], m[kSize];
  double params[kParamCount<M>][kSize];
  double sx[kSize], sy[kSize], sz[kSize];  // the spring, updated in place
  double fx[kSize], fy[kSize], fz[kSize];  // out: force on the sphere
  double tx[kSize], ty[kSize], tz[kSize];  // out: torque on the sphere
};

template <class M, bool kSame, bool kRolling>
[[gnu::always_inline]] inline void wall_law_loop(WallLanes<M>& b, std::size_t m, double dt,
                                                 const typename M::Params& same) {
  const auto kinematics = [&b](std::size_t l) {
    const Vec3 w{b.wx[l], b.wy[l], b.wz[l]};
    Kinematics kin;
    kin.overlap = b.overlap[l];
    kin.normal = {b.nx[l], b.ny[l], b.nz[l]};
    kin.v_rel = {b.vx[l], b.vy[l], b.vz[l]};
    kin.w_lever = w * b.r[l];
    kin.w_rel = w - Vec3{b.ox[l], b.oy[l], b.oz[l]};
    kin.r_eff = b.r[l];
    kin.m_eff = b.m[l];
    return kin;
  };
  const auto emit = [&b](std::size_t l, const Kinematics&, const ContactForce& f) {
    const Vec3 t = f.n_cross_ft * b.r[l] + f.rolling_torque;
    put(b.fx, b.fy, b.fz, l, f.force);
    put(b.tx, b.ty, b.tz, l, t);
  };
  law_over_lanes<M, kSame, kRolling>(b, m, dt, same, kinematics, emit);
}

template <class M>
TALUS_VECTOR_CLONES void wall_law_on_lanes(WallLanes<M>& b, std::size_t m, double dt,
                                           const typename M::Params* same) {
  if (same && !M::rolls(*same))
    wall_law_loop<M, true, false>(b, m, dt, *same);
  else if (same)
    wall_law_loop<M, true, true>(b, m, dt, *same);
  else
    wall_law_loop<M, false, true>(b, m, dt, {});
}

// Pass 2, over a share's contacts: the contact law, a run of Lanes::kSize contacts at a
// time: gather their inputs, apply the law to all of them at once, put the springs back.
// Each contact's result is the same whichever run and thread it falls in. Returns the deepest
// overlap ratio.
template <class M, bool kPeriodic>
double apply_law(const state::ParticleStore& p, const neighbor::VerletList& list,
                 const contact::PairTable& table, std::span<Vec3> xi, double dt,
                 const std::array<Vec3, 27>* shifts, ContactShare& share) {
  const std::size_t nc = share.pair.size;
  for (std::vector<double>& column : share.law)
    if (column.size() < nc) column.resize(nc);
  const std::uint32_t* const pair = share.pair.data.data();
  const typename M::Params* const same = only_params<M>(table);
  double most = 0.0;
  for (std::size_t c0 = 0; c0 < nc; c0 += Lanes<M>::kSize) {
    const std::size_t m = std::min(Lanes<M>::kSize, nc - c0);
    Lanes<M> b;
    for (std::size_t l = 0; l < m; ++l) {
      const std::uint32_t k = pair[c0 + l];
      const std::uint32_t i = list.owner[k], j = list.second[k];
      const Vec3 d = separation<kPeriodic>(p, list, i, k, shifts);
      const Vec3 v = p.v[i] - p.v[j];
      put(b.dx, b.dy, b.dz, l, d);
      put(b.vx, b.vy, b.vz, l, v);
      put(b.wix, b.wiy, b.wiz, l, p.w[i]);
      put(b.wjx, b.wjy, b.wjz, l, p.w[j]);
      b.ri[l] = p.radius[i];
      b.rj[l] = p.radius[j];
      b.inv_mass[l] = p.inv_mass[i] + p.inv_mass[j];
      if (!same) set_lane_params(b, l, table.params<M>(p.material[i], p.material[j]));
      put(b.sx, b.sy, b.sz, l, xi[k]);
    }
    auto at = [&](std::size_t col) { return share.law[col].data() + c0; };
    law_on_lanes(b, m, dt, {at(0), at(1), at(2), at(3), at(4), at(5), at(6), at(7), at(8)}, same);
    for (std::size_t l = 0; l < m; ++l) {
      xi[pair[c0 + l]] = {b.sx[l], b.sy[l], b.sz[l]};
      most = std::max(most, b.ratio[l]);
    }
  }
  return most;
}

// The results of the share's contacts that reach beyond its block (`cross`), packed for the
// thread that sums their second particles.
void pack_cross(const neighbor::VerletList& list, ContactShare& share) {
  if (share.cross_results.size() < share.cross.size) share.cross_results.resize(share.cross.size);
  for (std::size_t x = 0; x < share.cross.size; ++x) {
    const std::size_t c = share.cross.data[x];
    share.cross_results[x] = {list.second[share.pair.data[c]],
                              {share.law[0][c], share.law[1][c], share.law[2][c]},
                              {share.law[6][c], share.law[7][c], share.law[8][c]}};
  }
}

// Pass 3, for particles [lo, hi), given every share of the blocks before this one: their
// sums, in contact order, as one thread adding up the contacts one after the other would make
// them. First what the contacts of earlier blocks give its particles (those contacts' second
// particle is here: they are in the earlier shares' `cross_results`), then its own contacts. That
// is contact order for every particle, since a pair's owner comes before its second particle, and
// the contacts are in the order of their owners. The sums start from start_forces.
void sum_forces(state::ParticleStore& p, const neighbor::VerletList& list,
                std::span<const ContactShare> earlier, const ContactShare& own, std::size_t lo,
                std::size_t hi) {
  // Local pointers: the compiler cannot tell that the sums do not move the arrays.
  const std::uint32_t* const owner = list.owner.data();
  const std::uint32_t* const second = list.second.data();
  Vec3* const f = p.f.data();
  Vec3* const tq = p.t.data();
  auto force = [](const ContactShare& s, std::size_t c) {
    return Vec3{s.law[0][c], s.law[1][c], s.law[2][c]};
  };
  auto torque_i = [](const ContactShare& s, std::size_t c) {
    return Vec3{s.law[3][c], s.law[4][c], s.law[5][c]};
  };
  auto torque_j = [](const ContactShare& s, std::size_t c) {
    return Vec3{s.law[6][c], s.law[7][c], s.law[8][c]};
  };
  for (const ContactShare& s : earlier) {
    for (std::size_t x = 0; x < s.cross.size; ++x) {
      const CrossResult& r = s.cross_results[x];
      if (r.j >= lo && r.j < hi) {
        f[r.j] -= r.force;
        tq[r.j] += r.torque_j;
      }
    }
  }
  const std::uint32_t* const pair = own.pair.data.data();
  for (std::size_t c = 0; c < own.pair.size; ++c) {
    const std::uint32_t i = owner[pair[c]], j = second[pair[c]];
    const Vec3 fc = force(own, c);
    f[i] += fc;
    tq[i] += torque_i(own, c);
    if (j < hi) {
      f[j] -= fc;
      tq[j] += torque_j(own, c);
    }
  }
}

// The body force m g and no torque on particles [lo, hi), where their sums start: the pair
// loop is the one pass that writes every particle's force, so the step needs no pass of its
// own to clear them.
void start_forces(state::ParticleStore& p, std::size_t lo, std::size_t hi, Vec3 gravity) {
  Vec3* const f = p.f.data();
  Vec3* const tq = p.t.data();
  const double* const mass = p.mass.data();
  for (std::size_t i = lo; i < hi; ++i) {
    f[i] = gravity * mass[i];
    tq[i] = {};
  }
}

// How fast each thread did its work, in seconds per unit, folded into a running average
// over some sixteen calls. One call's figure counts at most twice or half the average: a
// thread descheduled for a moment must not shift the blocks for long.
void time_threads(std::span<const ContactShare> shares, std::vector<double>& unit_cost) {
  if (unit_cost.size() != shares.size()) unit_cost.assign(shares.size(), 0.0);
  for (std::size_t u = 0; u < shares.size(); ++u) {
    if (shares[u].work == 0) continue;
    const double c = shares[u].busy / static_cast<double>(shares[u].work);
    double& avg = unit_cost[u];
    avg = avg == 0.0 ? c : avg + (std::clamp(c, 0.5 * avg, 2.0 * avg) - avg) / 16.0;
  }
}

// Where the next call's blocks of particles start, so that each thread takes as long to the
// barrier before the sums (pair_loop): block t holds a share of this call's work (its near
// pairs, and its contacts by kContactWeight) in proportion to its thread's speed. Equal blocks of
// particles would not balance the threads: the contacts are where the packing is dense (in
// space-filling-curve order, the bottom of a bed first), and on a shared machine one core may run
// slower than the other for minutes. The splits are particle indices, which the blocks are made of:
// a reorder or a removal in between makes the split less even, never wrong, since any split gives
// the same forces.
void plan_blocks(const neighbor::VerletList& list, PairBuffer& buf, std::size_t blocks,
                 std::size_t n) {
  buf.next_start.clear();
  if (blocks <= 1) return;  // one thread: nothing to balance
  const std::span<const ContactShare> shares(buf.shares.data(), blocks);
  time_threads(shares, buf.unit_cost);
  const std::uint32_t* const owner = list.owner.data();
  auto owned_below = [owner](const std::uint32_t* a, std::size_t size, std::size_t q) {
    return static_cast<std::size_t>(
        std::partition_point(a, a + size, [&](std::uint32_t k) { return owner[k] < q; }) - a);
  };
  // The work of the pairs and contacts owned by particles [0, q).
  auto work_below = [&](std::size_t q) {
    std::size_t w = owned_below(buf.near.data(), buf.near.size(), q);
    for (const ContactShare& s : shares)
      w += kContactWeight * owned_below(s.pair.data.data(), s.pair.size, q);
    return w;
  };
  // Each thread's speed, 1 / unit cost; all the same until every thread has been timed.
  const bool timed = std::ranges::all_of(buf.unit_cost, [](double c) { return c > 0.0; });
  std::vector<double>& speed = buf.speed;
  speed.assign(blocks, 1.0);
  if (timed)
    for (std::size_t u = 0; u < blocks; ++u) speed[u] = 1.0 / buf.unit_cost[u];
  double all_speed = 0.0;
  for (double v : speed) all_speed += v;
  const double total = static_cast<double>(work_below(n));
  buf.next_start.assign(blocks + 1, n);
  buf.next_start[0] = 0;
  double faster = 0.0;  // the speeds of the threads before t
  for (std::size_t t = 1; t < blocks; ++t) {
    faster += speed[t - 1];
    // The first particle below which the work reaches the blocks before t's share.
    const auto target = static_cast<std::size_t>(total * faster / all_speed);
    std::size_t lo = buf.next_start[t - 1], hi = n;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (work_below(mid) < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    buf.next_start[t] = lo;
  }
}

template <class M, bool kPeriodic>
ContactStats pair_loop(state::ParticleStore& p, const neighbor::VerletList& list,
                       const contact::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                       double dt, const std::array<Vec3, 27>* shifts, Vec3 gravity) {
  if (buf.touching.size() != list.pair_count()) buf.reset(list.pair_count(), buf.near_skin);
  // The near pairs are good while every particle has moved less than half the near skin
  // (a hair less, for rounding) since they were found.
  const bool all = near_pairs_stale(p, buf, 0.499 * buf.near_skin);
  const std::size_t n = p.size();
  const int teams = core::team_for(n, kParallelMin);
  if (buf.shares.size() < static_cast<std::size_t>(teams))
    buf.shares.resize(static_cast<std::size_t>(teams));
  const std::span<ContactShare> shares(buf.shares);
  // The blocks of particles start where plan_blocks put them after the last call (equal
  // times for the threads); before it has, at equal shares of the listed pairs.
  const bool hinted = buf.next_start.size() == static_cast<std::size_t>(teams) + 1;
  auto start = [&](std::size_t t, std::size_t nt) -> std::size_t {
    if (hinted && nt == static_cast<std::size_t>(teams)) return std::min(buf.next_start[t], n);
    const std::size_t target = list.pair_count() * t / nt;
    return static_cast<std::size_t>(std::lower_bound(list.first.begin(), list.first.end(), target) -
                                    list.first.begin());
  };
  // Each thread: its block's contacts and their law, then (once every share is complete)
  // its particles' sums.
  const std::size_t blocks =
      core::in_blocks_from(n, teams, start, [&](std::size_t t, std::size_t lo, std::size_t hi) {
        ContactShare& own = shares[t];
        const double began = omp_get_wtime();
        const bool last_block = hi == n;
        if (all && last_block)
          find_contacts<M, kPeriodic, true, true>(p, list, xi, buf, shifts, lo, hi, own);
        else if (all)
          find_contacts<M, kPeriodic, true, false>(p, list, xi, buf, shifts, lo, hi, own);
        else if (last_block)
          find_contacts<M, kPeriodic, false, true>(p, list, xi, buf, shifts, lo, hi, own);
        else
          find_contacts<M, kPeriodic, false, false>(p, list, xi, buf, shifts, lo, hi, own);
        own.max_ratio = apply_law<M, kPeriodic>(p, list, table, xi, dt, shifts, own);
        pack_cross(list, own);
        // Before the wait, not after it: the sums take the longer on the block with more
        // particles, and the blocks are planned on the work before the barrier.
        start_forces(p, lo, hi, gravity);
        // Timed up to the barrier, where the threads wait for each other: planned on the whole
        // work, the blocks would even out the threads' totals while the later block, whose
        // sums also take in the contacts of the blocks before it that reach into it, came to
        // the barrier early and waited, and the other waited as long at the end.
        own.busy = omp_get_wtime() - began;
#pragma omp barrier
        sum_forces(p, list, shares.first(t), own, lo, hi);
      });
  if (all) {
    buf.near.clear();
    for (std::size_t t = 0; t < blocks; ++t) shares[t].near.append_to(buf.near);
    buf.near_at = p.x;
    buf.near_drift.reset();
    buf.near_fresh = true;
  }
  ContactStats stats;
  for (std::size_t t = 0; t < blocks; ++t) {
    stats.contacts += shares[t].pair.size;
    stats.max_overlap_ratio = std::max(stats.max_overlap_ratio, shares[t].max_ratio);
  }
  buf.contacts.clear();
  for (std::size_t t = 0; t < blocks; ++t)
    buf.contacts.emplace_back(shares[t].pair.data.data(), shares[t].pair.size);
  plan_blocks(list, buf, blocks, n);
  return stats;
}

// Wall pass 1a, over candidates [lo, hi): those not known to be still clear of their wall (the
// others get no force, and their springs were zeroed when they were found clear), into the
// share's `looked`, with no branch on the outcome, which is as good as random: each is written
// at the end of the list, which advances only if it is to be looked at. One loop for each run
// of candidates of one wall (they are in wall order), with its wall's bound. Returns how many.
std::size_t candidates_to_look_at(const state::ParticleStore& p,
                                  const neighbor::WallCandidates& cand, const WallBuffer& buf,
                                  std::size_t lo, std::size_t hi, WallShare& share) {
  share.looked.room(hi - lo + 1);
  std::uint32_t* const list = share.looked.data.data();
  std::size_t looks = 0;
  auto look_at = [&](std::size_t a, std::size_t b, auto moved2) {
    for (std::size_t e = a; e < b; ++e) {
      const std::uint32_t i = cand.particle[e];
      list[looks] = static_cast<std::uint32_t>(e);
      looks += !(moved2(p.x[i] - buf.clear_at[e]) < buf.clearance[e] * buf.clearance[e]);
    }
  };
  using Bound = geometry::DistanceBound;
  for (std::size_t e0 = lo, e1 = lo; e0 < hi; e0 = e1) {
    const std::uint16_t w = cand.wall[e0];
    // The run's end by bisection, not by a scan of the walls.
    e1 = static_cast<std::size_t>(
        std::upper_bound(cand.wall.begin() + static_cast<std::ptrdiff_t>(e0),
                         cand.wall.begin() + static_cast<std::ptrdiff_t>(hi), w) -
        cand.wall.begin());
    const Vec3 n = buf.bound[w].normal;
    switch (buf.bound[w].kind) {
      case Bound::Kind::kNormal:
        look_at(e0, e1, [n](const Vec3& d) { return Bound::squared<Bound::Kind::kNormal>(d, n); });
        break;
      case Bound::Kind::kAcross:
        look_at(e0, e1, [n](const Vec3& d) { return Bound::squared<Bound::Kind::kAcross>(d, n); });
        break;
      default:  // kNone has no clearance: every candidate is looked at
        look_at(e0, e1, [n](const Vec3& d) { return Bound::squared<Bound::Kind::kAny>(d, n); });
    }
  }
  return looks;
}

// Wall pass 1b: the nearest points of the `looks` candidates looked at, one dispatch on the
// shape for each run of candidates of one wall (in wall order, found by bisection), the
// chute's in a vector loop.
void nearest_of_looked(const state::ParticleStore& p, const neighbor::WallCandidates& cand,
                       const std::vector<geometry::Wall>& walls,
                       const std::vector<geometry::Pose>& pose, std::size_t looks,
                       WallShare& share) {
  if (share.at.size() < looks) {
    share.at.resize(looks);
    share.nearest.resize(looks);
  }
  const std::uint32_t* const list = share.looked.data.data();
  for (std::size_t q = 0; q < looks; ++q) share.at[q] = p.x[cand.particle[list[q]]];
  for (std::size_t q0 = 0, q1 = 0; q0 < looks; q0 = q1) {
    const std::uint16_t w = cand.wall[list[q0]];
    q1 = static_cast<std::size_t>(
        std::partition_point(list + q0, list + looks,
                             [&](std::uint32_t e) { return cand.wall[e] == w; }) -
        list);
    // A wall of several primitives is told each candidate's.
    const std::uint32_t* primitive = nullptr;
    if (geometry::primitive_count(walls[w].shape) > 1) {
      if (share.primitive.size() < looks) share.primitive.resize(looks);
      for (std::size_t q = q0; q < q1; ++q) share.primitive[q] = cand.primitive[list[q]];
      primitive = share.primitive.data() + q0;
    }
    // A moving wall's nearest points are found in its body frame, the normals turned back.
    const bool moves = walls[w].motion.moves();
    if (moves) {
      for (std::size_t q = q0; q < q1; ++q) share.at[q] = pose[w].to_body(share.at[q]);
    }
    geometry::nearest_points(walls[w].shape, {share.at.data() + q0, q1 - q0}, primitive,
                             share.nearest.data() + q0);
    if (moves) {
      for (std::size_t q = q0; q < q1; ++q)
        share.nearest[q].normal = pose[w].rotation.apply(share.nearest[q].normal);
    }
  }
}

// Wall pass 1c: of the candidates looked at, the touching ones (closer than model M's touch
// distance), with their particle, overlap and normal, into the share's `touching`, and the
// clear ones with their gap, each into a list of its own, again with no branch on the
// outcome. A NaN distance counts as touching, for the state check to catch.
template <class M>
void split_touching(const state::ParticleStore& p, const neighbor::WallCandidates& cand,
                    std::size_t looks, WallBuffer& buf, WallShare& share) {
  WallContacts& touching = share.touching;
  touching.room(looks + 1);
  share.clear.room(looks + 1);
  if (share.gap.size() < looks + 1) share.gap.resize(looks + 1);
  const std::uint32_t* const list = share.looked.data.data();
  std::uint32_t* const clear = share.clear.data.data();
  std::size_t found = 0, cleared = 0;
  for (std::size_t q = 0; q < looks; ++q) {
    const std::uint32_t e = list[q];
    const std::uint32_t i = cand.particle[e];
    const geometry::SurfacePoint& sp = share.nearest[q];
    const double ri = p.radius[i];
    const double overlap = ri - sp.distance;
    const bool touch = !(sp.distance >= M::touch_distance(ri));
    buf.clearance[e] = 0.0;
    touching.candidate[found] = e;
    touching.particle[found] = i;
    touching.overlap[found] = overlap;
    touching.normal[found] = -sp.normal;
    found += touch;
    clear[cleared] = e;
    share.gap[cleared] = -overlap;
    cleared += !touch;
  }
  touching.size = found;
  share.clear.size = cleared;
}

// Wall pass 1d: a candidate found clear has its spring zeroed and, where its wall's bound
// holds, where and by how much it was clear kept: a hair less than the gap, for the distance's
// rounding.
void keep_clearances(const state::ParticleStore& p, const neighbor::WallCandidates& cand,
                     std::span<Vec3> xi, WallBuffer& buf, const WallShare& share) {
  const std::uint32_t* const clear = share.clear.data.data();
  for (std::size_t c = 0; c < share.clear.size; ++c) {
    const std::uint32_t e = clear[c];
    xi[e] = {};
    const Vec3& x = p.x[cand.particle[e]];
    if (buf.bound[cand.wall[e]].holds_from(x)) {
      buf.clear_at[e] = x;
      buf.clearance[e] = share.gap[c] * (1.0 - 1e-9);
    }
  }
}

// Wall pass 1e, on one thread over all the touching contacts (a sphere's facets of one mesh
// may fall in two threads' blocks): of each sphere's touching facets of one mesh, the genuine
// contacts (geometry::TriangleMesh::genuine_contacts) stay, the others are dropped with their
// springs zeroed. A contact that moves on to a neighbouring facet (a sphere sliding across a
// shared edge) takes its spring along: a genuine contact with no spring yet takes the spring
// of a dropped one of the same sphere, of those the one whose normal is nearest its own.
void keep_genuine_contacts(const state::ParticleStore& p, const neighbor::WallCandidates& cand,
                           const std::vector<geometry::Wall>& walls, std::span<Vec3> xi,
                           WallContacts& c, WallBuffer& buf) {
  std::size_t out = 0;
  auto move = [&c, &out](std::size_t q) {
    c.candidate[out] = c.candidate[q];
    c.particle[out] = c.particle[q];
    c.overlap[out] = c.overlap[q];
    c.normal[out] = c.normal[q];
    ++out;
  };
  for (std::size_t q0 = 0, q1 = 0; q0 < c.size; q0 = q1) {
    const std::uint32_t i = c.particle[q0];
    const std::uint16_t w = cand.wall[c.candidate[q0]];
    q1 = q0 + 1;
    while (q1 < c.size && c.particle[q1] == i && cand.wall[c.candidate[q1]] == w) ++q1;
    const auto* mesh = std::get_if<geometry::TriangleMesh>(&walls[w].shape);
    if (!mesh || q1 - q0 == 1) {
      for (std::size_t q = q0; q < q1; ++q) move(q);
      continue;
    }
    const std::size_t n = q1 - q0;
    buf.facet.resize(n);
    buf.distance.resize(n);
    buf.keep.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      buf.facet[k] = cand.primitive[c.candidate[q0 + k]];
      buf.distance[k] = p.radius[i] - c.overlap[q0 + k];
    }
    const Vec3 x = walls[w].motion.moves() ? buf.pose[w].to_body(p.x[i]) : p.x[i];
    mesh->genuine_contacts(x, buf.facet, buf.distance, buf.keep);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t e = c.candidate[q0 + k];
      if (!buf.keep[k] || !(xi[e] == Vec3{})) continue;
      std::size_t from = n;
      double nearest = -2.0;
      for (std::size_t d = 0; d < n; ++d) {
        const std::uint32_t ed = c.candidate[q0 + d];
        if (buf.keep[d] || xi[ed] == Vec3{}) continue;
        const double cosine = core::dot(c.normal[q0 + k], c.normal[q0 + d]);
        if (cosine > nearest) {
          nearest = cosine;
          from = d;
        }
      }
      if (from < n) {
        xi[e] = xi[c.candidate[q0 + from]];
        xi[c.candidate[q0 + from]] = {};
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (buf.keep[k])
        move(q0 + k);
      else
        xi[c.candidate[q0 + k]] = {};
    }
  }
  c.size = out;
}

// Wall pass 2 on run r of the touching contacts `all`: gather, the law on lanes, the springs
// put back, and the results added to the particles (on one thread) or kept for the sums
// (`on_team`). Returns the run's deepest overlap ratio.
template <class M>
double wall_law_run(state::ParticleStore& p, const neighbor::WallCandidates& cand,
                    const std::vector<geometry::Wall>& walls, const contact::PairTable& table,
                    std::span<Vec3> xi, WallBuffer& buf, double dt, const WallContacts& all,
                    std::size_t r, bool on_team) {
  const typename M::Params* const same = only_params<M>(table);
  const std::size_t c0 = r * WallLanes<M>::kSize;
  const std::size_t m = std::min(WallLanes<M>::kSize, all.size - c0);
  const std::uint32_t* const e = all.candidate.data() + c0;
  const std::uint32_t* const i = all.particle.data() + c0;
  WallLanes<M> b;
  for (std::size_t l = 0; l < m; ++l) {
    put(b.nx, b.ny, b.nz, l, all.normal[c0 + l]);
    b.overlap[l] = all.overlap[c0 + l];
    const std::uint16_t w = cand.wall[e[l]];
    if (buf.moving[w]) {
      // The wall's velocity where it touches: its surface point, the overlap's depth beyond
      // the sphere's surface.
      const double radius = p.radius[i[l]];
      const Vec3 at = p.x[i[l]] + all.normal[c0 + l] * (radius - all.overlap[c0 + l]);
      const geometry::Motion& motion = walls[w].motion;
      put(b.vx, b.vy, b.vz, l, p.v[i[l]] - motion.velocity_at(at, buf.time));
      put(b.ox, b.oy, b.oz, l, motion.spin_at(buf.time));
    } else {
      put(b.vx, b.vy, b.vz, l, p.v[i[l]]);
      put(b.ox, b.oy, b.oz, l, Vec3{});
    }
    put(b.wx, b.wy, b.wz, l, p.w[i[l]]);
    b.r[l] = p.radius[i[l]];
    b.m[l] = p.mass[i[l]];
    if (!same)
      set_lane_params(b, l, table.params<M>(p.material[i[l]], walls[cand.wall[e[l]]].material));
    put(b.sx, b.sy, b.sz, l, xi[e[l]]);
  }
  wall_law_on_lanes<M>(b, m, dt, same);
  double run_max = 0.0;
  for (std::size_t l = 0; l < m; ++l) {
    xi[e[l]] = {b.sx[l], b.sy[l], b.sz[l]};
    const Vec3 force{b.fx[l], b.fy[l], b.fz[l]}, torque{b.tx[l], b.ty[l], b.tz[l]};
    buf.force[c0 + l] = force;
    if (on_team) {
      buf.torque[c0 + l] = torque;
    } else {
      p.f[i[l]] += force;
      p.t[i[l]] += torque;
    }
    run_max = std::max(run_max, b.overlap[l] / (2.0 * b.r[l]));
  }
  return run_max;
}

// The wall loop of model M: pass 1 (the touching candidates, in candidate order, with their
// overlap and normal) on the threads' blocks of candidates; pass 2, the law, a run of lanes at
// a time (as in pair_loop); pass 3, the sums, in candidate order, on one thread (a particle may
// touch several walls): on a team after pass 2 from its results, else as each run's results
// come, in the same order.
template <class M>
ContactStats wall_loop(state::ParticleStore& p, const neighbor::WallCandidates& cand,
                       const std::vector<geometry::Wall>& walls, const contact::PairTable& table,
                       std::span<Vec3> xi, WallBuffer& buf, double dt, double time) {
  const std::size_t nc = cand.size();
  if (buf.clearance.size() != nc) buf.reset(nc);
  buf.bound.resize(walls.size());
  buf.pose.resize(walls.size());
  buf.moving.resize(walls.size());
  buf.time = time;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const geometry::Motion& motion = walls[w].motion;
    // A moving wall's distance to a sphere changes as the wall moves too: no clearance holds,
    // and every candidate is looked at each step.
    buf.bound[w] =
        motion.moves() ? geometry::DistanceBound{} : geometry::distance_bound(walls[w].shape);
    buf.pose[w] = motion.pose(time);
    buf.moving[w] = motion.moving_at(time);
  }

  const int teams = core::team_for(nc, kParallelMin);
  if (buf.shares.size() < static_cast<std::size_t>(teams))
    buf.shares.resize(static_cast<std::size_t>(teams));
  const std::size_t blocks =
      core::in_blocks(nc, teams, [&](std::size_t t, std::size_t lo, std::size_t hi) {
        WallShare& share = buf.shares[t];
        const std::size_t looks = candidates_to_look_at(p, cand, buf, lo, hi, share);
        nearest_of_looked(p, cand, walls, buf.pose, looks, share);
        split_touching<M>(p, cand, looks, buf, share);
        keep_clearances(p, cand, xi, buf, share);
      });
  // The contacts in candidate order: one share's as they are, several joined.
  const bool joined = blocks > 1;
  buf.joined = joined;
  buf.have_contacts = true;
  if (joined) {
    buf.contacts.size = 0;
    for (std::size_t t = 0; t < blocks; ++t) buf.contacts.append(buf.shares[t].touching);
  }
  WallContacts& all = joined ? buf.contacts : buf.shares[0].touching;
  if (std::any_of(walls.begin(), walls.end(), [](const geometry::Wall& w) {
        return std::holds_alternative<geometry::TriangleMesh>(w.shape);
      }))
    keep_genuine_contacts(p, cand, walls, xi, all, buf);
  const std::size_t contacts = all.size;

  const std::size_t runs = (contacts + WallLanes<M>::kSize - 1) / WallLanes<M>::kSize;
  const bool on_team = core::worth_a_team(contacts, kParallelMin);
  if (buf.force.size() < contacts) buf.force.resize(contacts);
  if (on_team) buf.torque.resize(contacts);
  const double max_ratio = core::max_over<double>(runs, on_team, [&](std::size_t r) {
    return wall_law_run<M>(p, cand, walls, table, xi, buf, dt, all, r, on_team);
  });
  if (on_team) {
    for (std::size_t c = 0; c < contacts; ++c) {
      p.f[all.particle[c]] += buf.force[c];
      p.t[all.particle[c]] += buf.torque[c];
    }
  }
  return {contacts, max_ratio};
}

}  // namespace

namespace {

// Of the pair indices a[0 .. n), in list order, those whose pairs the list kept, by their new
// indices, in place: each run of pairs kept together moved down by one shift, and those
// between runs were dropped. on_kept(to, from) hears of each, where it goes and where it was.
// Returns how many are left.
template <class F>
std::size_t keep_pair_indices(std::uint32_t* a, std::size_t n, std::span<const std::uint32_t> kept,
                              F&& on_kept) {
  std::size_t left = 0, c = 0;
  neighbor::for_each_kept_run(kept, [&](std::size_t to, std::size_t from, std::size_t length) {
    while (c < n && a[c] < from) ++c;
    const auto shift = static_cast<std::uint32_t>(from - to);
    for (; c < n && a[c] < from + length; ++c) {
      on_kept(left, c);
      a[left++] = a[c] - shift;
    }
  });
  return left;
}

}  // namespace

void PairBuffer::remove(std::span<const std::uint32_t> kept,
                        std::span<const std::uint32_t> slot_after) {
  next_start.clear();
  if (!kept.empty() && kept.back() >= touching.size()) return reset(kept.size(), near_skin);
  neighbor::keep_entries(touching, kept);
  near.resize(keep_pair_indices(near.data(), near.size(), kept, [](std::size_t, std::size_t) {}));
  // The last pass's contacts left, with their results, which hold as they did: nothing moved.
  for (std::size_t t = 0; t < contacts.size(); ++t) {
    ContactShare& s = shares[t];
    s.pair.size = keep_pair_indices(s.pair.data.data(), s.pair.size, kept,
                                    [&s](std::size_t to, std::size_t from) {
                                      for (std::vector<double>& column : s.law)
                                        column[to] = column[from];
                                    });
    contacts[t] = {s.pair.data.data(), s.pair.size};
  }
  if (near_at.size() == slot_after.size())
    state::ParticleStore::keep_slots(near_at, slot_after);
  else
    near_fresh = false;
}

void WallBuffer::remove(std::span<const std::uint32_t> kept,
                        std::span<const std::uint32_t> slot_after) {
  if (!kept.empty() && kept.back() >= clearance.size()) return reset(kept.size());
  neighbor::keep_entries(clear_at, kept);
  neighbor::keep_entries(clearance, kept);
  if (!have_contacts) return;
  // The contacts and `kept` are both in candidate order: one walk through the two.
  WallContacts& c = joined ? contacts : shares[0].touching;
  std::size_t left = 0, k = 0;
  for (std::size_t q = 0; q < c.size; ++q) {
    while (k < kept.size() && kept[k] < c.candidate[q]) ++k;
    if (k == kept.size() || kept[k] != c.candidate[q]) continue;
    c.candidate[left] = static_cast<std::uint32_t>(k);
    c.particle[left] = slot_after[c.particle[q]];
    c.overlap[left] = c.overlap[q];
    c.normal[left] = c.normal[q];
    force[left] = force[q];
    ++left;
  }
  c.size = left;
}

ContactStats pair_forces(state::ParticleStore& p, const neighbor::VerletList& list,
                         const contact::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                         double dt, Vec3 gravity, const std::array<Vec3, 27>* shifts, double spread,
                         Vec3 common) {
  buf.near_drift.drifted(spread, common);
  return with_model(table.model(), [&](auto model) {
    using M = decltype(model);
    return shifts ? pair_loop<M, true>(p, list, table, xi, buf, dt, shifts, gravity)
                  : pair_loop<M, false>(p, list, table, xi, buf, dt, nullptr, gravity);
  });
}

ContactStats wall_forces(state::ParticleStore& p, const neighbor::WallCandidates& cand,
                         const std::vector<geometry::Wall>& walls, const contact::PairTable& table,
                         std::span<Vec3> xi, WallBuffer& buf, double dt, double time) {
  return with_model(table.model(), [&](auto model) {
    return wall_loop<decltype(model)>(p, cand, walls, table, xi, buf, dt, time);
  });
}

}  // namespace talus::contact
