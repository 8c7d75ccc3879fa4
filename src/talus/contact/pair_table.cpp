#include "talus/contact/pair_table.hpp"

#include "talus/contact/mixing.hpp"

namespace talus::contact {

PairTable::PairTable(std::vector<state::Material> materials)
    : materials_(std::move(materials)),
      table_(materials_.size() * materials_.size()),
      defined_(materials_.size() * materials_.size(), 0) {}

void PairTable::set(std::size_t a, std::size_t b, const state::PairProperties& p) {
  PairCoefficients c;
  c.youngs_eff = contact::effective_youngs(materials_[a], materials_[b]);
  c.shear_eff = contact::effective_shear(materials_[a], materials_[b]);
  c.beta = contact::damping_beta(p.restitution);
  c.friction = p.friction;
  c.rolling_friction = p.rolling_friction;
  c.restitution = p.restitution;
  table_[index(a, b)] = c;
  table_[index(b, a)] = c;
  defined_[index(a, b)] = 1;
  defined_[index(b, a)] = 1;
}

}  // namespace talus::contact
