#include "talus/contact/pair_table.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace talus::contact {

PairTable::PairTable(std::vector<state::Material> materials)
    : materials_(std::move(materials)),
      table_(materials_.size() * materials_.size()),
      defined_(materials_.size() * materials_.size(), 0) {}

void PairTable::set(std::size_t a, std::size_t b, const ModelParams& params) {
  if (any_set_ && params.index() != model_)
    throw std::invalid_argument("every contact pair must use the one model '" +
                                std::string(kModelNames[model_]) + "'");
  model_ = params.index();
  any_set_ = true;
  table_[index(a, b)] = params;
  table_[index(b, a)] = params;
  defined_[index(a, b)] = 1;
  defined_[index(b, a)] = 1;
}

double contact_time(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                    double r_eff, double v0) {
  return with_model(table(a, b).index(), [&](auto model) {
    using M = decltype(model);
    return M::contact_time(table.params<M>(a, b), m_eff, r_eff, v0);
  });
}

namespace {

// f(F_n) with F_n(overlap) the pair's normal force by its model at rest (no approach speed).
template <class F>
double with_normal_force(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                         double r_eff, F&& f) {
  return with_model(table(a, b).index(), [&](auto model) {
    using M = decltype(model);
    const typename M::Params& c = table.params<M>(a, b);
    return f([&](double overlap) {
      Kinematics k;
      k.overlap = overlap;
      k.normal = {0.0, 0.0, 1.0};
      k.r_eff = r_eff;
      k.m_eff = m_eff;
      Vec3 xi;
      return M::force(c, k, 1.0, xi).normal_force;
    });
  });
}

}  // namespace

double rest_overlap(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                    double r_eff, double load) {
  return with_normal_force(table, a, b, m_eff, r_eff, [&](auto normal_force) {
    // The elastic force grows with the overlap: bisection, in the logarithm of the overlap.
    double lo = 1e-12 * r_eff, hi = 10.0 * r_eff;
    if (normal_force(hi) < load) return hi;
    for (int k = 0; k < 200 && hi > lo * (1.0 + 1e-12); ++k) {
      const double mid = std::sqrt(lo * hi);
      (normal_force(mid) < load ? lo : hi) = mid;
    }
    return hi;
  });
}

double overlap_energy(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                      double r_eff, double overlap) {
  return with_normal_force(table, a, b, m_eff, r_eff, [&](auto normal_force) {
    // Simpson's rule; the force is smooth in the overlap (Hertz: a 3/2 power, linear: exact).
    constexpr int kIntervals = 64;
    const double h = overlap / kIntervals;
    double sum = normal_force(0.0) + normal_force(overlap);
    for (int k = 1; k < kIntervals; ++k) sum += (k % 2 ? 4.0 : 2.0) * normal_force(k * h);
    return sum * h / 3.0;
  });
}

}  // namespace talus::contact
