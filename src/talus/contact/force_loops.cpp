#include "talus/contact/force_loops.hpp"

#include <algorithm>
#include <cmath>

#include "talus/contact/hertz_mindlin.hpp"
#include "talus/contact/mixing.hpp"

namespace talus::contact {

namespace {

// The pair loop, compiled once with and once without periodic image shifts, chosen once per
// call (never per contact).
template <bool kPeriodic>
ContactStats pair_loop(state::ParticleStore& p, const neighbor::VerletList& list,
                       const state::PairTable& table, std::span<Vec3> xi, PairBuffer& buf,
                       double dt, const std::array<Vec3, 27>* shifts) {
  const std::size_t n = p.size();
  buf.resize(list.pair_count());
  std::size_t contacts = 0;
  double max_ratio = 0.0;

#pragma omp parallel for schedule(dynamic, 64) reduction(+ : contacts) reduction(max : max_ratio) \
    if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi_pos = p.x[i];
    const double ri = p.radius[i];
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::uint32_t j = list.second[k];
      Vec3 d = p.x[j] - xi_pos;
      if constexpr (kPeriodic) d += (*shifts)[list.image[k]];
      const double cut = ri + p.radius[j];
      const double dist2 = core::norm2(d);
      if (dist2 >= cut * cut) {
        xi[k] = {};
        buf.force[k] = {};
        buf.torque_i[k] = {};
        buf.torque_j[k] = {};
        continue;
      }
      const double dist = std::sqrt(dist2);
      const double rj = p.radius[j];
      Kinematics kin;
      kin.overlap = cut - dist;
      kin.normal = d / dist;
      kin.v_rel = p.v[i] - p.v[j];
      kin.w_lever = p.w[i] * ri + p.w[j] * rj;
      kin.w_rel = p.w[i] - p.w[j];
      kin.r_eff = harmonic(ri, rj);
      // 1/m* = 1/m_i + 1/m_j; a fixed particle has 1/m = 0, like a wall.
      kin.m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
      const ContactForce c = hertz_mindlin(table(p.material[i], p.material[j]), kin, dt, xi[k]);
      buf.force[k] = c.force;
      buf.torque_i[k] = c.n_cross_ft * ri + c.rolling_torque;
      buf.torque_j[k] = c.n_cross_ft * rj - c.rolling_torque;
      ++contacts;
      max_ratio = std::max(max_ratio, kin.overlap / (2.0 * std::min(ri, rj)));
    }
  }

#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 f, t;
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      f += buf.force[k];
      t += buf.torque_i[k];
    }
    for (std::uint32_t r = list.rev_first[i]; r < list.rev_first[i + 1]; ++r) {
      const std::uint32_t k = list.rev_pair[r];
      f -= buf.force[k];
      t += buf.torque_j[k];
    }
    p.f[i] += f;
    p.t[i] += t;
  }
  return {contacts, max_ratio};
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
                         std::span<Vec3> xi, double dt) {
  ContactStats stats;
  for (std::size_t e = 0; e < cand.size(); ++e) {
    const std::uint32_t i = cand.particle[e];
    const geometry::Wall& wall = walls[cand.wall[e]];
    const geometry::SurfacePoint sp = geometry::nearest(wall.shape, p.x[i]);
    const double ri = p.radius[i];
    if (sp.distance >= ri) {
      xi[e] = {};
      continue;
    }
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
    p.f[i] += c.force;
    p.t[i] += c.n_cross_ft * ri + c.rolling_torque;
    ++stats.contacts;
    stats.max_overlap_ratio = std::max(stats.max_overlap_ratio, kin.overlap / (2.0 * ri));
  }
  return stats;
}

}  // namespace talus::contact
