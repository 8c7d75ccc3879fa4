#pragma once
// Bead sizes: one diameter, or a particle-size distribution (PSD) between two cut-offs, given
// as a lognormal, a normal or a uniform law or as a measured sieve table (the cumulative mass
// below each size), by mass or by number. A SizeSampler draws diameters from one so that the
// mass inserted in each size class follows the distribution to within one bead of the class.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "talus/core/archive.hpp"
#include "talus/core/rng.hpp"

namespace talus::insert {

// Distributions are tabulated on a grid of diameters between the cut-offs; between grid points
// the mass density is constant (a sieve table's own assumption), so the number density goes as
// 1/d^3 there and both cumulative curves are exact integrals of one density.
class SizeDistribution {
 public:
  enum class Basis : std::uint8_t { kMass, kNumber };

  // Every bead of diameter d.
  static SizeDistribution single(double d);
  // ln d normal with median `median` and geometric standard deviation gsd (> 1), between the
  // cut-offs lo and hi.
  static SizeDistribution lognormal(double median, double gsd, double lo, double hi, Basis basis);
  // Normal with mean and standard deviation sd, between the cut-offs.
  static SizeDistribution normal(double mean, double sd, double lo, double hi, Basis basis);
  // Uniform density between lo and hi.
  static SizeDistribution uniform(double lo, double hi, Basis basis);
  // A sieve table: (d, share of the mass below d) rows, d increasing, the share rising from 0
  // at the first row to 1 at the last (interpolated linearly between rows).
  static SizeDistribution table(const std::vector<std::pair<double, double>>& rows);

  bool is_single() const { return d_.size() == 1; }
  double min() const { return d_.front(); }
  double max() const { return d_.back(); }
  // Share of the mass, and of the number of beads, below d.
  double mass_below(double d) const;
  double number_below(double d) const;
  // The diameter below which the given share of the mass (or number) lies.
  double mass_quantile(double u) const;
  double number_quantile(double u) const;
  // Mean bead mass over density: E[pi d^3 / 6] by number, m^3.
  double mean_volume() const;
  // The size classes SizeSampler keeps the mass of: a sieve table's rows, else 16 classes of
  // equal mass. Bounds, increasing, from min() to max().
  const std::vector<double>& class_bounds() const { return classes_; }

 private:
  static SizeDistribution tabulate(std::vector<double> d, std::vector<double> density, Basis basis);
  // The share of cdf below d, within(a, b) the part of d's grid interval [a, b] below d.
  template <class Within>
  double share_below(const std::vector<double>& cdf, double d, Within within) const;
  static double quantile_of(const std::vector<double>& d, const std::vector<double>& cdf, double u,
                            bool cubic);
  std::vector<double> d_;       // grid, increasing
  std::vector<double> mass_;    // cumulative share of the mass at each grid point
  std::vector<double> number_;  // cumulative share of the number
  std::vector<double> classes_;
};

// Draws diameters so that each size class's inserted mass stays within one of its beads of its
// share of the mass inserted: the next bead is of the class furthest behind its share, its
// size drawn by number within the class (a draw by mass would over-weight its large end).
class SizeSampler {
 public:
  SizeSampler() = default;
  SizeSampler(SizeDistribution sizes, std::uint64_t seed);

  // The next bead's diameter; the same until commit() (a bead that found no place yet).
  double peek();
  // The peeked bead was inserted, with this mass.
  void commit(double mass);

  const SizeDistribution& sizes() const { return sizes_; }
  // Mass inserted in each class (class_bounds().size() - 1 of them; one for a single size).
  const std::vector<double>& class_mass() const { return class_mass_; }
  std::vector<double> class_shares() const;

  void save(core::ArchiveWriter& out) const;
  void restore(core::ArchiveReader& in);

 private:
  SizeDistribution sizes_;
  std::vector<double> share_;  // of the mass, per class
  std::vector<double> class_mass_;
  core::Rng rng_{0};
  double pending_ = 0.0;  // 0: none drawn
  std::size_t pending_class_ = 0;
};

}  // namespace talus::insert
