#include "talus/contact/pair_table.hpp"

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

}  // namespace talus::contact
