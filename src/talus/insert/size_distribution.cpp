#include "talus/insert/size_distribution.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace talus::insert {

namespace {

// Grid intervals of an analytic law: fine enough that a constant density per interval moves
// no quantile by more than a few parts in 10^5 of the range.
constexpr std::size_t kGridIntervals = 512;
// Classes of equal mass an analytic law is kept in.
constexpr std::size_t kClasses = 16;

// The number of beads per unit volume of solid in [a, b] when the volume is spread evenly over
// the diameters there: int_a^b d^-3 dd / (b - a), over the volume pi/6 of a unit sphere's d^3.
double beads_per_volume(double a, double b) {
  return 6.0 / std::numbers::pi * 0.5 * (1.0 / (a * a) - 1.0 / (b * b)) / (b - a);
}

void check_cutoffs(double lo, double hi) {
  if (!(lo > 0.0 && std::isfinite(hi) && hi > lo))
    throw std::invalid_argument(
        fmt::format("the cut-offs must satisfy 0 < min < max, got min = {} m, max = {} m", lo, hi));
}

}  // namespace

SizeDistribution SizeDistribution::single(double d) {
  if (!(d > 0.0 && std::isfinite(d)))
    throw std::invalid_argument(fmt::format("a diameter must be > 0 m, got {}", d));
  SizeDistribution s;
  s.d_ = {d};
  s.mass_ = {1.0};
  s.number_ = {1.0};
  s.classes_ = {d, d};
  return s;
}

SizeDistribution SizeDistribution::tabulate(std::vector<double> d, std::vector<double> density,
                                            Basis basis) {
  // density[i]: the law's density (per unit diameter, by its basis) over [d[i], d[i+1]].
  // Mass (as solid volume) and number of each interval; the mass is spread evenly over it.
  const std::size_t n = d.size() - 1;
  std::vector<double> mass(n), number(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = d[i], b = d[i + 1];
    if (basis == Basis::kMass) {
      mass[i] = density[i] * (b - a);
    } else {
      // int_a^b (pi/6) d^3 dd per bead of the interval's density.
      mass[i] = density[i] * std::numbers::pi / 24.0 * (b * b * b * b - a * a * a * a);
    }
    number[i] = mass[i] * beads_per_volume(a, b);
  }
  double m_all = 0.0, n_all = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    m_all += mass[i];
    n_all += number[i];
  }
  if (!(m_all > 0.0 && std::isfinite(m_all)))
    throw std::invalid_argument("the distribution holds no mass between its cut-offs");
  SizeDistribution s;
  s.d_ = std::move(d);
  s.mass_.assign(n + 1, 0.0);
  s.number_.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.mass_[i + 1] = s.mass_[i] + mass[i] / m_all;
    s.number_[i + 1] = s.number_[i] + number[i] / n_all;
  }
  s.mass_.back() = s.number_.back() = 1.0;
  s.classes_.push_back(s.min());
  for (std::size_t k = 1; k < kClasses; ++k)
    s.classes_.push_back(s.mass_quantile(static_cast<double>(k) / kClasses));
  s.classes_.push_back(s.max());
  return s;
}

SizeDistribution SizeDistribution::lognormal(double median, double gsd, double lo, double hi,
                                             Basis basis) {
  check_cutoffs(lo, hi);
  if (!(median > 0.0 && std::isfinite(median)))
    throw std::invalid_argument(fmt::format("the median must be > 0 m, got {}", median));
  if (!(gsd > 1.0 && std::isfinite(gsd)))
    throw std::invalid_argument(
        fmt::format("the geometric standard deviation must be > 1, got {}", gsd));
  // On a grid even in ln d, where the law is a Gaussian.
  const double s = std::log(gsd), mu = std::log(median);
  std::vector<double> d(kGridIntervals + 1), density(kGridIntervals);
  for (std::size_t i = 0; i <= kGridIntervals; ++i)
    d[i] = lo * std::pow(hi / lo, static_cast<double>(i) / kGridIntervals);
  for (std::size_t i = 0; i < kGridIntervals; ++i) {
    const double x = std::sqrt(d[i] * d[i + 1]);
    const double z = (std::log(x) - mu) / s;
    density[i] = std::exp(-0.5 * z * z) / x;  // per unit d: the 1/d of the change of variable
  }
  return tabulate(std::move(d), std::move(density), basis);
}

SizeDistribution SizeDistribution::normal(double mean, double sd, double lo, double hi,
                                          Basis basis) {
  check_cutoffs(lo, hi);
  if (!(sd > 0.0 && std::isfinite(sd) && std::isfinite(mean)))
    throw std::invalid_argument(
        fmt::format("the standard deviation must be > 0 m, got {} (mean {} m)", sd, mean));
  std::vector<double> d(kGridIntervals + 1), density(kGridIntervals);
  for (std::size_t i = 0; i <= kGridIntervals; ++i)
    d[i] = lo + (hi - lo) * static_cast<double>(i) / kGridIntervals;
  for (std::size_t i = 0; i < kGridIntervals; ++i) {
    const double z = (0.5 * (d[i] + d[i + 1]) - mean) / sd;
    density[i] = std::exp(-0.5 * z * z);
  }
  return tabulate(std::move(d), std::move(density), basis);
}

SizeDistribution SizeDistribution::uniform(double lo, double hi, Basis basis) {
  check_cutoffs(lo, hi);
  std::vector<double> d(kGridIntervals + 1);
  for (std::size_t i = 0; i <= kGridIntervals; ++i)
    d[i] = lo + (hi - lo) * static_cast<double>(i) / kGridIntervals;
  return tabulate(std::move(d), std::vector<double>(kGridIntervals, 1.0), basis);
}

SizeDistribution SizeDistribution::table(const std::vector<std::pair<double, double>>& rows) {
  if (rows.size() < 2)
    throw std::invalid_argument("a sieve table needs at least two rows [diameter, share below]");
  std::vector<double> d, density;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto [di, fi] = rows[i];
    if (!(di > 0.0 && std::isfinite(di) && fi >= 0.0 && fi <= 1.0))
      throw std::invalid_argument(fmt::format(
          "row {}: [{}, {}] must be a diameter > 0 m and a share in [0, 1]", i + 1, di, fi));
    if (i > 0 && !(di > rows[i - 1].first && fi >= rows[i - 1].second))
      throw std::invalid_argument(
          fmt::format("row {}: the diameters must increase and the shares never fall ([{}, {}] "
                      "after [{}, {}])",
                      i + 1, di, fi, rows[i - 1].first, rows[i - 1].second));
    d.push_back(di);
    if (i > 0) density.push_back((fi - rows[i - 1].second) / (di - rows[i - 1].first));
  }
  if (rows.front().second != 0.0 || rows.back().second != 1.0)
    throw std::invalid_argument(
        fmt::format("the shares must run from 0 (the first row, the smallest size) to 1 (the "
                    "last), got {} to {}",
                    rows.front().second, rows.back().second));
  SizeDistribution s = tabulate(d, std::move(density), Basis::kMass);
  s.classes_ = d;  // the sieve classes themselves
  return s;
}

template <class Within>
double SizeDistribution::share_below(const std::vector<double>& cdf, double d,
                                     Within within) const {
  if (is_single()) return d >= d_[0] ? 1.0 : 0.0;
  if (d <= min()) return 0.0;
  if (d >= max()) return 1.0;
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(d_.begin(), d_.end(), d) - d_.begin()) - 1;
  return cdf[i] + (cdf[i + 1] - cdf[i]) * within(d_[i], d_[i + 1]);
}

double SizeDistribution::mass_below(double d) const {
  return share_below(mass_, d, [d](double a, double b) { return (d - a) / (b - a); });
}

double SizeDistribution::number_below(double d) const {
  // The even spread of volume over [a, b]: beads below d go as a^-2 - d^-2.
  return share_below(number_, d, [d](double a, double b) {
    return (1.0 / (a * a) - 1.0 / (d * d)) / (1.0 / (a * a) - 1.0 / (b * b));
  });
}

double SizeDistribution::quantile_of(const std::vector<double>& d, const std::vector<double>& cdf,
                                     double u, bool cubic) {
  u = std::clamp(u, 0.0, 1.0);
  // The first interval whose upper share reaches u (flat intervals, holding nothing, skipped).
  const std::size_t i = std::min<std::size_t>(
      static_cast<std::size_t>(std::lower_bound(cdf.begin() + 1, cdf.end(), u) - cdf.begin()) - 1,
      d.size() - 2);
  const double span = cdf[i + 1] - cdf[i];
  const double part = span > 0.0 ? (u - cdf[i]) / span : 0.0;
  const double a = d[i], b = d[i + 1];
  if (!cubic) return a + (b - a) * part;
  const double inv2 = 1.0 / (a * a) - part * (1.0 / (a * a) - 1.0 / (b * b));
  return 1.0 / std::sqrt(inv2);
}

double SizeDistribution::mass_quantile(double u) const {
  return is_single() ? d_[0] : quantile_of(d_, mass_, u, false);
}

double SizeDistribution::number_quantile(double u) const {
  return is_single() ? d_[0] : quantile_of(d_, number_, u, true);
}

double SizeDistribution::mean_volume() const {
  if (is_single()) return std::numbers::pi / 6.0 * d_[0] * d_[0] * d_[0];
  double beads = 0.0;  // per unit volume of solid
  for (std::size_t i = 0; i + 1 < d_.size(); ++i)
    beads += (mass_[i + 1] - mass_[i]) * beads_per_volume(d_[i], d_[i + 1]);
  return 1.0 / beads;
}

SizeSampler::SizeSampler(SizeDistribution sizes, std::uint64_t seed)
    : sizes_(std::move(sizes)), rng_(seed) {
  const std::vector<double>& b = sizes_.class_bounds();
  for (std::size_t k = 0; k + 1 < b.size(); ++k)
    share_.push_back(sizes_.is_single() ? 1.0
                                        : sizes_.mass_below(b[k + 1]) - sizes_.mass_below(b[k]));
  class_mass_.assign(share_.size(), 0.0);
}

double SizeSampler::peek() {
  if (pending_ > 0.0) return pending_;
  double total = 0.0;
  for (double m : class_mass_) total += m;
  // The class furthest behind its share (the largest share first, while nothing is in).
  std::size_t best = 0;
  double behind = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < share_.size(); ++k) {
    if (share_[k] <= 0.0) continue;
    const double deficit = share_[k] * total - class_mass_[k] + 1e-12 * share_[k];
    if (deficit > behind) {
      behind = deficit;
      best = k;
    }
  }
  pending_class_ = best;
  const std::vector<double>& b = sizes_.class_bounds();
  const double lo = sizes_.number_below(b[best]), hi = sizes_.number_below(b[best + 1]);
  pending_ = sizes_.number_quantile(lo + (hi - lo) * rng_.uniform());
  pending_ = std::clamp(pending_, b[best], b[best + 1]);
  return pending_;
}

void SizeSampler::commit(double mass) {
  class_mass_[pending_class_] += mass;
  pending_ = 0.0;
}

std::vector<double> SizeSampler::class_shares() const { return share_; }

void SizeSampler::save(core::ArchiveWriter& out) const {
  out.put_vector(class_mass_);
  out.put(rng_.state());
  out.put(pending_);
  out.put(static_cast<std::uint64_t>(pending_class_));
}

void SizeSampler::restore(core::ArchiveReader& in) {
  const std::size_t classes = class_mass_.size();
  in.get_vector(class_mass_);
  if (class_mass_.size() != classes)
    throw core::ArchiveError("a size distribution saved with other classes");
  rng_ = core::Rng::from_state(in.get<std::uint64_t>());
  in.get(pending_);
  pending_class_ = in.get<std::uint64_t>();
  // (A sampler never used, of a species of one size beside a distribution, has no classes.)
  if (classes > 0 && pending_class_ >= classes)
    throw core::ArchiveError("a size class out of range");
}

}  // namespace talus::insert
