#pragma once
// Dense table of the contact model's mixed parameters, one entry per ordered material pair,
// set once from the materials and [[contacts]] entries (PHYSICS.md section 1). Every pair of
// one table uses the same model (contact/models.hpp), which the force loops choose once.

#include <cstddef>
#include <variant>
#include <vector>

#include "talus/contact/models.hpp"
#include "talus/state/material.hpp"

namespace talus::contact {

class PairTable {
 public:
  PairTable() = default;
  explicit PairTable(std::vector<state::Material> materials);

  // Sets both orders of the pair. Throws std::invalid_argument when `params` is of another
  // model than the pairs already set.
  void set(std::size_t a, std::size_t b, const ModelParams& params);
  bool has(std::size_t a, std::size_t b) const { return defined_[index(a, b)]; }
  const ModelParams& operator()(std::size_t a, std::size_t b) const { return table_[index(a, b)]; }
  // The pair's parameters, which must be of model M.
  template <class M>
  const typename M::Params& params(std::size_t a, std::size_t b) const {
    return std::get<typename M::Params>(table_[index(a, b)]);
  }
  // The index in Models of the model every pair uses (the first, the default, when none is set).
  std::size_t model() const { return model_; }

  const std::vector<state::Material>& materials() const { return materials_; }

 private:
  std::size_t index(std::size_t a, std::size_t b) const { return a * materials_.size() + b; }
  std::vector<state::Material> materials_;
  std::vector<ModelParams> table_;
  std::vector<char> defined_;
  std::size_t model_ = 0;
  bool any_set_ = false;
};

// The contact time of an elastic-or-damped impact at approach speed v0 between a pair of
// this table, by its model (for `talus check` and the time-step test).
double contact_time(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                    double r_eff, double v0);

// The overlap at which a pair of this table carries `load` (N) at rest, by its model's own
// normal force (for telling a material too soft for its beads' weight from a time step too
// large); 10 r_eff when even that does not carry it.
double rest_overlap(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                    double r_eff, double load);

// The elastic energy a pair of this table holds at rest at `overlap` (J): the work of its
// model's normal force at zero approach speed, from touching to that overlap.
double overlap_energy(const PairTable& table, std::size_t a, std::size_t b, double m_eff,
                      double r_eff, double overlap);

}  // namespace talus::contact
