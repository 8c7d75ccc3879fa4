#include "talus/contact/force_loops.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "talus/contact/hertz_mindlin.hpp"
#include "talus/contact/mixing.hpp"
#include "talus/core/parallel.hpp"

namespace talus::contact {

namespace {

// The pair loop, compiled once with and once without periodic image shifts, chosen once per
// call (never per contact).
template <bool kPeriodic>
Vec3 separation(const state::ParticleStore& p, const neighbor::VerletList& list, std::uint32_t i,
                std::uint32_t k, const std::array<Vec3, 27>* shifts) {
  Vec3 d = p.x[list.second[k]] - p.x[i];
  if constexpr (kPeriodic) d += (*shifts)[list.image[k]];
  return d;
}

// Pass 1: the touching pairs, in list order, into buf.pair. One flat loop over the pairs,
// with no branch on the outcome (which is as good as random, and mispredicted would cost more
// than the test itself): each pair is written at the end of the found ones, and the count
// advances only if it touches. Each thread scans an equal share of the pairs and the shares
// are joined in order. The arrays are read through local pointers: the byte-sized `touching`
// store may alias anything, and would otherwise make the compiler reload every address.
template <bool kPeriodic>
void find_contacts(const state::ParticleStore& p, const neighbor::VerletList& list,
                   std::span<Vec3> xi, PairBuffer& buf, const std::array<Vec3, 27>* shifts) {
  const std::size_t np = list.pair_count();
  const int teams = p.size() >= kParallelMin ? omp_get_max_threads() : 1;
  buf.found.resize(static_cast<std::size_t>(teams));
  const std::size_t blocks =
      core::in_blocks(np, teams, [&](std::size_t t, std::size_t lo, std::size_t hi) {
        std::vector<std::uint32_t>& out = buf.found[t];
        out.resize(hi - lo + 1);  // room for every pair to touch, and one more write
        std::uint32_t* const pair_out = out.data();
        const Vec3* const x = p.x.data();
        const double* const radius = p.radius.data();
        const std::uint32_t* const owner = list.owner.data();
        const std::uint32_t* const second = list.second.data();
        const std::uint8_t* const image = list.image.data();
        std::uint8_t* const touching = buf.touching.data();
        Vec3* const spring = xi.data();
        std::size_t found = 0;
        for (std::size_t k = lo; k < hi; ++k) {
          const std::uint32_t i = owner[k], j = second[k];
          Vec3 d = x[j] - x[i];
          if constexpr (kPeriodic) d += (*shifts)[image[k]];
          const double cut = radius[i] + radius[j];
          const std::uint8_t touch = core::norm2(d) < cut * cut;
          pair_out[found] = static_cast<std::uint32_t>(k);
          found += touch;
          if (touching[k] > touch) spring[k] = {};  // the contact opened (rare: predicted)
          touching[k] = touch;
        }
        out.resize(found);
      });
  buf.pair.clear();
  for (std::size_t t = 0; t < blocks; ++t)
    buf.pair.insert(buf.pair.end(), buf.found[t].begin(), buf.found[t].end());
}

template <bool kPeriodic>
ContactStats pair_loop(state::ParticleStore& p, const neighbor::VerletList& list,
                       const state::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                       double dt, const std::array<Vec3, 27>* shifts) {
  if (buf.touching.size() != list.pair_count()) buf.reset(list.pair_count());
  find_contacts<kPeriodic>(p, list, xi, buf, shifts);
  const std::size_t nc = buf.pair.size();
  buf.force.resize(nc);
  buf.torque_i.resize(nc);
  buf.torque_j.resize(nc);

  // Pass 2: the contact law on each contact; every iteration costs the same, so equal blocks
  // balance the threads.
  double max_ratio = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_ratio) if (p.size() >= kParallelMin)
  for (std::size_t c = 0; c < nc; ++c) {
    const std::uint32_t k = buf.pair[c];
    const std::uint32_t i = list.owner[k];
    const std::uint32_t j = list.second[k];
    const Vec3 d = separation<kPeriodic>(p, list, i, k, shifts);
    const double ri = p.radius[i], rj = p.radius[j];
    const double dist = core::norm(d);
    Kinematics kin;
    kin.overlap = ri + rj - dist;
    kin.normal = d / dist;
    kin.v_rel = p.v[i] - p.v[j];
    kin.w_lever = p.w[i] * ri + p.w[j] * rj;
    kin.w_rel = p.w[i] - p.w[j];
    kin.r_eff = harmonic(ri, rj);
    // 1/m* = 1/m_i + 1/m_j; a fixed particle has 1/m = 0, like a wall.
    kin.m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
    const ContactForce f = hertz_mindlin(table(p.material[i], p.material[j]), kin, dt, xi[k]);
    buf.force[c] = f.force;
    buf.torque_i[c] = f.n_cross_ft * ri + f.rolling_torque;
    buf.torque_j[c] = f.n_cross_ft * rj - f.rolling_torque;
    max_ratio = std::max(max_ratio, kin.overlap / (2.0 * std::min(ri, rj)));
  }

  // Pass 3: the sums, in contact order.
  for (std::size_t c = 0; c < nc; ++c) {
    const std::uint32_t k = buf.pair[c];
    const std::uint32_t i = list.owner[k], j = list.second[k];
    p.f[i] += buf.force[c];
    p.t[i] += buf.torque_i[c];
    p.f[j] -= buf.force[c];
    p.t[j] += buf.torque_j[c];
  }
  return {nc, max_ratio};
}

}  // namespace

ContactStats pair_forces(state::ParticleStore& p, const neighbor::VerletList& list,
                         const state::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                         double dt, const std::array<Vec3, 27>* shifts) {
  return shifts ? pair_loop<true>(p, list, table, xi, buf, dt, shifts)
                : pair_loop<false>(p, list, table, xi, buf, dt, nullptr);
}

ContactStats wall_forces(state::ParticleStore& p, const neighbor::WallCandidates& cand,
                         const std::vector<geometry::Wall>& walls, const state::PairTable& table,
                         std::span<Vec3> xi, WallBuffer& buf, double dt) {
  const std::size_t nc = cand.size();
  const bool parallel = nc >= kParallelMin && omp_get_max_threads() > 1;
  if (parallel) {
    buf.force.resize(nc);
    buf.torque.resize(nc);
    buf.touching.resize(nc);
  }
  std::size_t contacts = 0;
  double max_ratio = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : contacts) reduction(max : max_ratio) \
    if (parallel)
  for (std::size_t e = 0; e < nc; ++e) {
    const std::uint32_t i = cand.particle[e];
    const geometry::Wall& wall = walls[cand.wall[e]];
    const geometry::SurfacePoint sp = geometry::nearest(wall.shape, p.x[i]);
    const double ri = p.radius[i];
    Vec3 force, torque;
    if (sp.distance >= ri) {
      xi[e] = {};
    } else {
      // The wall is a partner of infinite radius and mass, at rest (PHYSICS.md section 1).
      Kinematics kin;
      kin.overlap = ri - sp.distance;
      kin.normal = -sp.normal;
      kin.v_rel = p.v[i];
      kin.w_lever = p.w[i] * ri;
      kin.w_rel = p.w[i];
      kin.r_eff = ri;
      kin.m_eff = p.mass[i];
      const ContactForce c = hertz_mindlin(table(p.material[i], wall.material), kin, dt, xi[e]);
      force = c.force;
      torque = c.n_cross_ft * ri + c.rolling_torque;
      ++contacts;
      max_ratio = std::max(max_ratio, kin.overlap / (2.0 * ri));
    }
    if (parallel) {
      buf.force[e] = force;
      buf.torque[e] = torque;
      buf.touching[e] = sp.distance < ri;
    } else if (sp.distance < ri) {
      p.f[i] += force;
      p.t[i] += torque;
    }
  }
  // The same sums in the same order as on one thread: a particle may touch several walls.
  for (std::size_t e = 0; parallel && e < nc; ++e) {
    if (!buf.touching[e]) continue;
    const std::uint32_t i = cand.particle[e];
    p.f[i] += buf.force[e];
    p.t[i] += buf.torque[e];
  }
  return {contacts, max_ratio};
}

}  // namespace talus::contact
