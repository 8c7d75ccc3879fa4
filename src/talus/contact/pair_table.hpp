#pragma once
// Dense table of mixed contact coefficients, one entry per ordered material pair, computed
// once from the materials and [[contacts]] entries (PHYSICS.md section 1).

#include <vector>

#include "talus/state/material.hpp"

namespace talus::contact {

struct PairCoefficients {
  double youngs_eff = 0.0;  // Y*, Pa
  double shear_eff = 0.0;   // G*, Pa
  double beta = 0.0;        // from the restitution, <= 0
  double friction = 0.0;
  double rolling_friction = 0.0;
  double restitution = 1.0;
};

class PairTable {
 public:
  PairTable() = default;
  explicit PairTable(std::vector<state::Material> materials);

  void set(std::size_t a, std::size_t b, const state::PairProperties& p);
  bool has(std::size_t a, std::size_t b) const { return defined_[index(a, b)]; }
  const PairCoefficients& operator()(std::size_t a, std::size_t b) const {
    return table_[index(a, b)];
  }
  const std::vector<state::Material>& materials() const { return materials_; }

 private:
  std::size_t index(std::size_t a, std::size_t b) const { return a * materials_.size() + b; }
  std::vector<state::Material> materials_;
  std::vector<PairCoefficients> table_;
  std::vector<char> defined_;
};

}  // namespace talus::contact
