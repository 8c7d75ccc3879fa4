#include "talus/output/fields_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "talus/core/constants.hpp"
#include "talus/core/error.hpp"
#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/measure/segregation.hpp"
#include "talus/neighbor/periodic_box.hpp"

namespace talus::output {

namespace {

using core::Vec3;

// The symmetric part of f (x) r, as ss tt nn sn st tn (s, t, n = x, y, z of the chute frame).
void symmetric(const Vec3& f, const Vec3& r, double* out) {
  out[0] = f.x * r.x;
  out[1] = f.y * r.y;
  out[2] = f.z * r.z;
  out[3] = 0.5 * (f.x * r.z + f.z * r.x);
  out[4] = 0.5 * (f.x * r.y + f.y * r.x);
  out[5] = 0.5 * (f.y * r.z + f.z * r.y);
}

}  // namespace

FieldsWriter::FieldsWriter(std::filesystem::path dir, FieldsSpec spec)
    : Observer(engine::Trigger::interval(spec.interval)),
      dir_(std::move(dir)),
      spec_(std::move(spec)) {
  const double h = spec_.spacing, reach = spec_.kernel.reach();
  // n from below the base by the kernel's reach (a bead on the base spreads below it), at
  // multiples of the spacing; the axis grows upwards as the beads need it.
  n_axis_.spacing = h;
  n_axis_.origin = -h * (std::ceil(reach / h) + 1.0);
  n_axis_.count = 0;
  const double ls = spec_.s_hi - spec_.s_lo, lt = spec_.t_hi - spec_.t_lo;
  if (!spec_.map) {
    t_axis_ = {0.5 * (spec_.t_lo + spec_.t_hi), 1.0, 1, false};
    area_ = ls * lt;
  } else if (spec_.t_periodic) {
    const double cells = std::max(1.0, std::round(lt / h));
    t_axis_ = {spec_.t_lo + 0.5 * lt / cells, lt / cells, static_cast<std::size_t>(cells), true};
    area_ = ls;
  } else {
    const double lo = h * std::floor((spec_.t_lo - reach) / h);
    t_axis_ = {lo, h, static_cast<std::size_t>(std::ceil((spec_.t_hi + reach - lo) / h)) + 1,
               false};
    area_ = ls;
  }
  trigger().start(spec_.start);
}

void FieldsWriter::restart_at(double time) {
  set_time_origin(time);
  sums_.clear();
  n_axis_.count = 0;
  samples_ = 0;
  trigger().start(time + spec_.start);
}

FieldsWriter::Point FieldsWriter::frame(const Vec3& x) const {
  Point p;
  p.s = neighbor::wrap_into(x.x, 0.0, spec_.s_period);
  p.t = spec_.t_periodic ? neighbor::wrap_into(x.y, spec_.t_lo, spec_.t_hi - spec_.t_lo) : x.y;
  p.n = x.z - spec_.base->elevation(p.s);
  return p;
}

bool FieldsWriter::in_region(const Point& p) const {
  if (p.s < spec_.s_lo || p.s >= spec_.s_hi) return false;
  return spec_.map || (p.t >= spec_.t_lo && p.t < spec_.t_hi);
}

double FieldsWriter::node_volume() const {
  return n_axis_.spacing * (spec_.map ? t_axis_.spacing * area_ : area_);
}

void FieldsWriter::grow_to(double n_top) {
  const double need = n_top + spec_.kernel.reach() + n_axis_.spacing - n_axis_.origin;
  const auto count = static_cast<std::size_t>(std::max(0.0, std::ceil(need / n_axis_.spacing)));
  if (count <= n_axis_.count) return;
  n_axis_.count = count;
  sums_.resize(count * t_axis_.count * stride(), 0.0);
}

void FieldsWriter::spread(const Point& p, const double* values, std::size_t first,
                          std::size_t count) {
  measure::axis_weights(n_axis_, spec_.kernel, p.n, wn_);
  if (spec_.map) {
    measure::axis_weights(t_axis_, spec_.kernel, p.t, wt_);
  } else {
    wt_.assign(1, {0, 1.0});  // integrated across the strip: the area divides
  }
  const std::size_t st = stride();
  for (const measure::NodeWeight& a : wn_) {
    for (const measure::NodeWeight& b : wt_) {
      const double w = a.weight * b.weight / area_;
      double* node = sums_.data() + (a.node * t_axis_.count + b.node) * st + first;
      for (std::size_t k = 0; k < count; ++k) node[k] += w * values[k];
    }
  }
}

void FieldsWriter::observe(const engine::Simulation& sim) {
  const state::ParticleStore& p = sim.particles();
  // A split run's rank spreads its own beads and the contacts it counts (own_contact_count's
  // rule), and the sample's sums are added over the ranks: every rank then has the same.
  const std::size_t own = sim.owned_count();
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < own; ++i) {
    if (p.is_fixed(i)) continue;
    const Point q = frame(p.x[i]);
    if (in_region(q)) top = std::max(top, q.n);
  }
  sim.max_over_ranks({&top, 1});
  if (top > -std::numeric_limits<double>::infinity()) grow_to(top);
  if (n_axis_.count == 0) grow_to(0.0);
  std::vector<double> before;
  if (sim.domain()) {
    before.swap(sums_);
    sums_.assign(before.size(), 0.0);
  }
  const auto counted = [&](std::uint32_t i, std::uint32_t j) {
    const bool oi = i < own, oj = j < own;
    return (oi && oj) || (oi && p.id[i] < p.id[j]) || (oj && p.id[j] < p.id[i]);
  };
  double v[11];
  for (std::size_t i = 0; i < own; ++i) {
    if (p.is_fixed(i)) continue;
    const Point q = frame(p.x[i]);
    if (!in_region(q)) continue;
    const Vec3 u = sim.velocity(i);
    const double m = p.mass[i];
    v[0] = m;
    v[1] = core::sphere_volume(p.radius[i]);
    v[2] = m * u.x;
    v[3] = m * u.y;
    v[4] = m * u.z;
    symmetric(m * u, u, v + 5);
    spread(q, v, 0, 11);
    if (p.species[i] < spec_.labels.size()) spread(q, v, kBase + 5 * p.species[i], 5);
  }
  // A contact's stress along the segment it acts over: f (x) r per unit volume, integrated
  // along r (the midpoint rule, at least four points per kernel width).
  const auto segment = [&](const Vec3& a, const Vec3& b, const Vec3& force) {
    if (!in_region(frame(0.5 * (a + b)))) return;
    const Vec3 r = b - a;
    const int q =
        std::max(2, static_cast<int>(std::ceil(4.0 * core::norm(r) / spec_.kernel.width)));
    double tensor[6];
    symmetric(force, r, tensor);
    for (double& c : tensor) c /= q;
    for (int k = 0; k < q; ++k) spread(frame(a + ((k + 0.5) / q) * r), tensor, 11, 6);
  };
  sim.for_each_pair_contact([&](const engine::PairContact& c) {
    if (!counted(c.i, c.j)) return;
    const bool fi = p.is_fixed(c.i), fj = p.is_fixed(c.j);
    const Vec3 xi = p.x[c.i];
    if (!fi && !fj) return segment(xi, xi + c.branch, c.force);
    if (fi && fj) return;
    // A glued bead is the boundary: from the moving bead's centre to the contact point.
    const double d = core::norm(c.branch);
    const double overlap = p.radius[c.i] + p.radius[c.j] - d;
    const Vec3 unit = c.branch / d;
    if (!fi) return segment(xi, xi + (p.radius[c.i] - 0.5 * overlap) * unit, c.force);
    const Vec3 xj = xi + c.branch;
    segment(xj, xj - (p.radius[c.j] - 0.5 * overlap) * unit, -c.force);
  });
  sim.for_each_wall_contact([&](const engine::WallContact& c) {
    const Vec3 xi = p.x[c.i];
    segment(xi, xi + (p.radius[c.i] - 0.5 * c.overlap) * c.normal, c.force);
  });
  if (sim.domain()) {
    sim.sum_over_ranks(sums_);
    for (std::size_t k = 0; k < sums_.size(); ++k) sums_[k] += before[k];
  }
  ++samples_;
}

std::vector<FieldsWriter::Node> FieldsWriter::nodes() const {
  std::vector<Node> out;
  const double per = samples_ ? 1.0 / static_cast<double>(samples_) : 0.0;
  const std::size_t st = stride(), species = spec_.labels.size();
  for (std::size_t kn = 0; kn < n_axis_.count; ++kn) {
    for (std::size_t kt = 0; kt < t_axis_.count; ++kt) {
      const double* s = sums_.data() + (kn * t_axis_.count + kt) * st;
      Node n;
      n.t = spec_.map ? t_axis_.node(kt) : t_axis_.origin;
      n.n = n_axis_.node(kn);
      n.mass = per * s[0];
      n.volume = per * s[1];
      n.momentum = per * Vec3{s[2], s[3], s[4]};
      for (int c = 0; c < 6; ++c) {
        n.kinetic[c] = per * s[5 + c];
        n.contact[c] = per * s[11 + c];
      }
      for (std::size_t k = 0; k < species; ++k) {
        const double* sp = s + kBase + 5 * k;
        n.species_mass.push_back(per * sp[0]);
        n.species_volume.push_back(per * sp[1]);
        n.species_momentum.push_back(per * Vec3{sp[2], sp[3], sp[4]});
      }
      out.push_back(std::move(n));
    }
  }
  return out;
}

std::string FieldsWriter::csv() const {
  const std::vector<Node> all = nodes();
  const std::size_t nt = t_axis_.count, species = spec_.labels.size();
  const double none = measure::kNoData;
  std::string out = spec_.map ? "t,n" : "n";
  out +=
      ",packing,density,vs,vt,vn,temperature,sigma_ss,sigma_tt,sigma_nn,sigma_sn,sigma_st,"
      "sigma_tn,pressure,shear_rate,inertial,mu";
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < species; ++k) {
    double mass = 0.0;
    for (const Node& n : all) mass += n.species_mass[k];
    if (mass > 0.0) shown.push_back(k);
  }
  for (std::size_t k : shown) out += fmt::format(",packing_{0},vs_{0},vn_{0}", spec_.labels[k]);
  out += ",phi\n";
  const auto vs = [&](std::size_t idx) {
    return all[idx].mass > 0.0 ? all[idx].momentum.x / all[idx].mass : none;
  };
  for (std::size_t idx = 0; idx < all.size(); ++idx) {
    const Node& n = all[idx];
    const double rho = n.mass;
    const Vec3 V = rho > 0.0 ? n.momentum / rho : Vec3{none, none, none};
    // sigma_k = -(sum m v v W - rho V V), about the node's mean velocity; sigma = sigma_k +
    // sigma_c. Compression is negative; the pressure is -tr(sigma) / 3.
    double sigma[6], kin[6];
    symmetric(rho * V, V, kin);
    for (int c = 0; c < 6; ++c) {
      kin[c] = rho > 0.0 ? -(n.kinetic[c] - kin[c]) : 0.0;
      sigma[c] = kin[c] + n.contact[c];
    }
    const double temperature = rho > 0.0 ? -(kin[0] + kin[1] + kin[2]) / (3.0 * rho) : none;
    const double pressure = -(sigma[0] + sigma[1] + sigma[2]) / 3.0;
    // dV_s/dn by central differences along n (one-sided at the ends of the grid).
    const std::size_t kn = idx / nt;
    const std::size_t below = kn > 0 ? idx - nt : idx,
                      above = kn + 1 < all.size() / nt ? idx + nt : idx;
    const double dn = all[above].n - all[below].n;
    const double shear = dn > 0.0 ? (vs(above) - vs(below)) / dn : none;
    double dsum = 0.0;
    for (std::size_t k = 0; k < species; ++k) dsum += n.species_volume[k] * spec_.diameters[k];
    const double d = n.volume > 0.0 ? dsum / n.volume : none;
    const double rho_p = n.volume > 0.0 ? rho / n.volume : none;
    const double inertial =
        pressure > 0.0 ? std::fabs(shear) * d / std::sqrt(pressure / rho_p) : none;
    const double mu = sigma[2] != 0.0 ? std::fabs(sigma[3]) / std::fabs(sigma[2]) : none;
    out += spec_.map ? fmt::format("{:.6g},{:.6g}", n.t, n.n) : fmt::format("{:.6g}", n.n);
    out += fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", n.volume, rho, V.x, V.y, V.z,
                       temperature);
    for (double c : sigma) out += fmt::format(",{:.6g}", c);
    out += fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g}", pressure, shear, inertial, mu);
    for (std::size_t k : shown) {
      const double m = n.species_mass[k];
      out += fmt::format(",{:.6g},{:.6g},{:.6g}", n.species_volume[k],
                         m > 0.0 ? n.species_momentum[k].x / m : none,
                         m > 0.0 ? n.species_momentum[k].z / m : none);
    }
    out +=
        fmt::format(",{:.6g}\n", n.volume > 0.0 ? n.species_volume[spec_.small] / n.volume : none);
  }
  return out;
}

void FieldsWriter::finish(const engine::Simulation& sim) {
  if (sim.domain() && sim.domain()->rank() != 0) return;  // every rank has the sums; 0 writes
  io::write_file_atomically(dir_ / fmt::format("fields_{}.csv", spec_.name), csv());
}

void FieldsWriter::save(core::ArchiveWriter& out) const {
  out.section("fields");
  out.put<std::uint64_t>(samples_);
  out.put<std::uint64_t>(n_axis_.count);
  out.put<std::uint64_t>(t_axis_.count);
  out.put_vector(sums_);
}

void FieldsWriter::restore(core::ArchiveReader& in) {
  in.expect_section("fields");
  samples_ = in.get<std::uint64_t>();
  n_axis_.count = in.get<std::uint64_t>();
  if (in.get<std::uint64_t>() != t_axis_.count)
    throw core::ArchiveError("fields saved on a different grid across t");
  in.get_vector(sums_);
  if (sums_.size() != n_axis_.count * t_axis_.count * stride())
    throw core::ArchiveError("fields saved for a different grid or number of species");
}

}  // namespace talus::output
